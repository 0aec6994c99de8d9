#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "stap_symbolic/errors.hpp"

namespace stap::symbolic {

/// One S-expression of a PDDL file: a token (lower-cased, since PDDL names are case-insensitive) or a
/// parenthesised list, with the location where it starts.
struct SExpr {
  bool is_list = false;
  std::string token;
  std::vector<SExpr> items;
  SourceLocation where;

  bool is_token(std::string_view text) const { return !is_list && token == text; }
  /// What the node is, for "found ..." in error messages: the token, `(head ...)` or `()`.
  std::string describe() const;
};

/// Reads the single top-level expression of `text` (`;` starts a comment). Throws PddlError on unbalanced
/// parentheses, an empty file or text after the expression.
SExpr read_sexpr(std::string_view text, const std::string& file);

}  // namespace stap::symbolic
