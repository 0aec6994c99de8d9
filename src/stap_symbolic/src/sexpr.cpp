#include "stap_symbolic/sexpr.hpp"

#include <cctype>

namespace stap::symbolic {

std::string SExpr::describe() const {
  if (!is_list) return "'" + token + "'";
  if (items.empty()) return "'()'";
  if (!items.front().is_list) return "'(" + items.front().token + " ...)'";
  return "a list";
}

namespace {

class Reader {
 public:
  Reader(std::string_view text, const std::string& file) : text_(text) { where_.file = file; where_.line = 1; where_.column = 1; }

  SExpr read_top() {
    skip_space();
    if (at_end()) throw PddlError(where_, "expected '(', found the end of the file");
    SExpr top = read();
    skip_space();
    if (!at_end()) throw PddlError(where_, "expected the end of the file, found more text");
    return top;
  }

 private:
  bool at_end() const { return pos_ >= text_.size(); }

  void advance() {
    if (text_[pos_] == '\n') {
      ++where_.line;
      where_.column = 1;
    } else {
      ++where_.column;
    }
    ++pos_;
  }

  void skip_space() {
    while (!at_end()) {
      char c = text_[pos_];
      if (c == ';') {
        while (!at_end() && text_[pos_] != '\n') advance();
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        advance();
      } else {
        return;
      }
    }
  }

  SExpr read() {
    SExpr node;
    node.where = where_;
    char c = text_[pos_];
    if (c == ')') throw PddlError(where_, "expected an expression, found ')'");
    if (c == '(') {
      node.is_list = true;
      advance();
      for (;;) {
        skip_space();
        if (at_end()) throw PddlError(node.where, "expected ')' closing this '(', found the end of the file");
        if (text_[pos_] == ')') {
          advance();
          return node;
        }
        node.items.push_back(read());
      }
    }
    while (!at_end()) {
      char d = text_[pos_];
      if (d == '(' || d == ')' || d == ';' || std::isspace(static_cast<unsigned char>(d))) break;
      node.token.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(d))));
      advance();
    }
    return node;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  SourceLocation where_;
};

}  // namespace

SExpr read_sexpr(std::string_view text, const std::string& file) { return Reader(text, file).read_top(); }

}  // namespace stap::symbolic
