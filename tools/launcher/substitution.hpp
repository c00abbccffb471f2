// ${var} expansion for launch-file strings.
#pragma once

#include <map>
#include <string>

#include "launch_spec.hpp"

namespace pf::launch {

// Replaces every ${name} in `value.text` with vars.at(name). "$${" yields a literal "${"
// so shell snippets can still use ${...}; any other '$' is left alone (sh -c scripts use
// $1, $$ and friends). Throws LaunchFileError (with `file`, the string's key path and line)
// for an unknown variable or an unterminated or empty ${.
std::string expand_vars(const SourcedString& value, const std::map<std::string, std::string>& vars,
                        const std::string& file);

}  // namespace pf::launch
