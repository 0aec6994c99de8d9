#pragma once

#include <string>
#include <string_view>

#include "stap_symbolic/pddl.hpp"

namespace stap::symbolic {

/// Parses a domain. Supported: `:typing` with a type hierarchy (supertypes named only after `-` are
/// declared implicitly), `:constants`, `=`, negative preconditions, and/or/not/imply/exists/forall in
/// conditions, forall/when in effects, the empty effect `(and )`. Requirements are recorded, not enforced:
/// `or` and `exists` work when `:requirements` omits them, as in the reference's domains. Throws PddlError
/// naming file:line:column for syntax errors and for unknown predicates, types, constants and variables,
/// wrong arities and duplicate names.
Domain parse_domain(std::string_view text, const std::string& file = "<domain>");

/// Parses a problem of `domain` (its `(:domain ...)` must name it). Same errors as parse_domain.
Problem parse_problem(std::string_view text, const Domain& domain, const std::string& file = "<problem>");

/// Reads and parses a file; an unreadable file is a PddlError at line 0.
Domain load_domain(const std::string& path);
Problem load_problem(const std::string& path, const Domain& domain);

}  // namespace stap::symbolic
