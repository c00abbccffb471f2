#pragma once
// What two OMG IDL texts (an MCAP "omgidl" schema, as pf-logger stores it, and this build's IDL)
// say about one struct: whether the recorded bytes of it still decode here. A struct that only
// gained members at its end does: in CDR of a final struct those come after every recorded one,
// so the recorded bytes, followed by zeros, are a sample with the new members 0 (or empty).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pf::mcap {

// The members `type` ("pf::msg::LockstepAck", or its last component) has in `this_idl` after
// those it has in `recorded_idl`, where that is the only difference: the recorded members are,
// in order and word for word, its first ones, and every type or constant they name is defined
// alike in both texts. Empty: the struct is the same. nullopt: it is missing from either text,
// or differs otherwise (a member changed, removed or inserted, or a type it uses changed).
// Comments and layout do not count.
std::optional<std::vector<std::string>> appended_members(std::string_view recorded_idl,
                                                         std::string_view this_idl, std::string_view type);

// Whether `idl` defines `type` as a struct (a schema without IDL text, as some writers leave it,
// tells nothing about it).
bool defines_struct(std::string_view idl, std::string_view type);

}  // namespace pf::mcap
