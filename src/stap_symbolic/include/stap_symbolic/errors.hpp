#pragma once

#include <string>

#include "stap_core/errors.hpp"

namespace stap::symbolic {

/// Where a token starts in a PDDL file (1-based line and column).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// Malformed or inconsistent PDDL: a syntax error, an unknown predicate, type, object or variable, a wrong
/// arity, a duplicate name. The message reads "file:line:column: expected X, found Y" (or the problem
/// found, for semantic errors) so an editor can jump to it.
class PddlError : public stap::InvalidArgumentError {
 public:
  PddlError(SourceLocation where, const std::string& message)
      : stap::InvalidArgumentError(where.file + ":" + std::to_string(where.line) + ":" +
                                   std::to_string(where.column) + ": " + message),
        where_(std::move(where)) {}
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

/// A plan that names an unknown action or object, or has the wrong number of arguments (a plan that is
/// well-formed but not executable is a ValidationResult, not an error).
class PlanFormatError : public stap::InvalidArgumentError {
 public:
  using stap::InvalidArgumentError::InvalidArgumentError;
};

}  // namespace stap::symbolic
