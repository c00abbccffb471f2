#include "mcap/omgidl_evolution.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

namespace pf::mcap {
namespace {

using Tokens = std::vector<std::string>;

bool identifier_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_identifier(const std::string& token) { return !token.empty() && identifier_start(token[0]); }

// Words and punctuation, comments dropped: layout and comments never change a type.
Tokens tokenize(std::string_view text) {
  Tokens out;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (text.substr(i, 2) == "//") {
      i = text.find('\n', i);
      if (i == std::string_view::npos) break;
    } else if (text.substr(i, 2) == "/*") {
      i = text.find("*/", i + 2);
      if (i == std::string_view::npos) break;
      i += 2;
    } else if (identifier_char(c)) {
      // A number keeps its '.', so 0.5 stays one token.
      std::size_t j = i;
      while (j < text.size() && (identifier_char(text[j]) || (!identifier_start(c) && text[j] == '.'))) ++j;
      out.emplace_back(text.substr(i, j - i));
      i = j;
    } else if (c == '"' || c == '\'') {
      std::size_t j = i + 1;
      while (j < text.size() && text[j] != c) j += text[j] == '\\' ? 2 : 1;
      j = std::min(j + 1, text.size());
      out.emplace_back(text.substr(i, j - i));
      i = j;
    } else if (text.substr(i, 2) == "::") {
      out.emplace_back("::");
      i += 2;
    } else {
      out.emplace_back(1, c);
      ++i;
    }
  }
  return out;
}

// The words of the language: anything else a member names must be defined in the text.
bool is_keyword(const std::string& word) {
  static const std::set<std::string, std::less<>> keywords{
      "module", "struct",  "union",   "switch",   "case",   "default", "enum",     "bitmask",
      "bitset", "typedef", "const",   "unsigned", "short",  "long",    "float",    "double",
      "char",   "wchar",   "boolean", "octet",    "string", "wstring", "sequence", "map",
      "fixed",  "any",     "Object",  "native",   "int8",   "uint8",   "int16",    "uint16",
      "int32",  "uint32",  "int64",   "uint64",   "TRUE",   "FALSE"};
  return keywords.count(word) > 0;
}

// Tokens with every annotation (@name or @name(...)) dropped: for finding what a list refers to.
Tokens without_annotations(const Tokens& t) {
  Tokens out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != "@") {
      out.push_back(t[i]);
      continue;
    }
    i += 1;  // its name
    if (i + 1 < t.size() && t[i + 1] == "(") {
      int depth = 0;
      for (i += 1; i < t.size(); ++i) {
        if (t[i] == "(") ++depth;
        if (t[i] == ")" && --depth == 0) break;
      }
    }
  }
  return out;
}

// The names a declaration declares (`double x, y[3];` declares x and y): each identifier right
// before a ',', a '[' or the end, outside template brackets.
std::vector<std::string> declarators(const Tokens& declaration) {
  const Tokens t = without_annotations(declaration);
  std::vector<std::string> out;
  int angle = 0;
  bool in_bounds = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == "<") ++angle;
    if (t[i] == ">") --angle;
    if (t[i] == "[") in_bounds = true;
    if (t[i] == "]") in_bounds = false;
    if (angle != 0 || in_bounds || !is_identifier(t[i]) || is_keyword(t[i])) continue;
    if (i + 1 == t.size() || t[i + 1] == "," || t[i + 1] == "[" || t[i + 1] == "=") out.push_back(t[i]);
  }
  return out;
}

// A struct's or union's members, each its tokens up to its ';'.
std::vector<Tokens> members(const Tokens& body) {
  std::vector<Tokens> out;
  Tokens current;
  for (const auto& token : body) {
    if (token == ";") {
      if (!current.empty()) out.push_back(std::move(current));
      current.clear();
    } else {
      current.push_back(token);
    }
  }
  return out;
}

struct Definition {
  std::string kind;           // struct, union, enum, bitmask, bitset, typedef, const; "" if ambiguous
  Tokens tokens;              // its leading annotations, then from the keyword to its end
  Tokens body;                // between its braces (struct, union, enum, bitmask, bitset)
  std::set<std::string> own;  // the names it declares inside: its members, enumerators, labels
};

using Definitions = std::map<std::string, Definition, std::less<>>;

// The annotations right before position `keyword` (@final struct ...) start where this returns.
std::size_t annotations_start(const Tokens& t, std::size_t keyword) {
  std::size_t start = keyword;
  while (start > 0) {
    std::size_t k = start - 1;
    if (t[k] == ")") {
      int depth = 0;
      for (;; --k) {
        if (t[k] == ")") ++depth;
        if (t[k] == "(" && --depth == 0) break;
        if (k == 0) return start;
      }
      if (k == 0) return start;
      --k;
    }
    if (k == 0 || !is_identifier(t[k]) || t[k - 1] != "@") return start;
    start = k - 1;
  }
  return start;
}

// Every named definition, by its simple name; one defined twice (in two modules) is kept only
// when alike, else it is marked ambiguous.
Definitions definitions(const Tokens& t) {
  Definitions out;
  auto keep = [&out](const std::string& name, const Definition& d) {
    auto [it, fresh] = out.try_emplace(name, d);
    if (!fresh && it->second.tokens != d.tokens) it->second.kind.clear();
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::string& word = t[i];
    const bool braced =
        word == "struct" || word == "union" || word == "enum" || word == "bitmask" || word == "bitset";
    if (braced) {
      if (i + 1 >= t.size()) break;
      std::size_t open = i + 2;
      while (open < t.size() && t[open] != "{" && t[open] != ";") ++open;
      if (open >= t.size() || t[open] == ";") continue;  // a forward declaration
      int depth = 0;
      std::size_t close = open;
      for (; close < t.size(); ++close) {
        if (t[close] == "{") ++depth;
        if (t[close] == "}" && --depth == 0) break;
      }
      if (close >= t.size()) break;
      const auto from = static_cast<long>(annotations_start(t, i));
      Definition d{word,
                   Tokens(t.begin() + from, t.begin() + static_cast<long>(close) + 1),
                   Tokens(t.begin() + static_cast<long>(open) + 1, t.begin() + static_cast<long>(close)),
                   {}};
      if (word == "enum" || word == "bitmask") {
        for (const auto& token : without_annotations(d.body))
          if (is_identifier(token)) d.own.insert(token);
      } else {
        for (const auto& member : members(d.body)) {
          for (const auto& name : declarators(member)) d.own.insert(name);
          // A union's case labels name its discriminator's values.
          const Tokens plain = without_annotations(member);
          for (std::size_t k = 0; k + 1 < plain.size(); ++k)
            if (plain[k] == "case" && is_identifier(plain[k + 1])) d.own.insert(plain[k + 1]);
        }
      }
      keep(t[i + 1], d);
      if (word != "struct" && word != "union") i = close;  // nothing inside defines a type
    } else if (word == "typedef" || word == "const") {
      std::size_t end = i;
      while (end < t.size() && t[end] != ";") ++end;
      if (end >= t.size()) break;
      const Tokens declaration(t.begin() + static_cast<long>(i) + 1, t.begin() + static_cast<long>(end));
      const Definition d{
          word, Tokens(t.begin() + static_cast<long>(i), t.begin() + static_cast<long>(end)), {}, {}};
      // A constant's name is the word before its '='; a typedef may declare several.
      std::vector<std::string> names;
      if (word == "const") {
        for (std::size_t k = 0; k + 1 < declaration.size(); ++k)
          if (declaration[k + 1] == "=" && is_identifier(declaration[k])) names.push_back(declaration[k]);
      } else {
        names = declarators(declaration);
      }
      for (const auto& name : names) keep(name, d);
      i = end;
    }
  }
  return out;
}

// Whether every word `tokens` refers to is a keyword, one of `own` (names declared there), or
// defined alike in both texts, and so on for the words of those definitions. A word neither text
// defines (from an #include, say) cannot be vouched for.
bool alike_in_both(const Tokens& tokens, const std::set<std::string>& own, const Definitions& recorded,
                   const Definitions& ours, std::set<std::string>& checked) {
  for (const auto& word : without_annotations(tokens)) {
    if (!is_identifier(word) || is_keyword(word) || own.count(word) || checked.count(word)) continue;
    const auto r = recorded.find(word);
    const auto o = ours.find(word);
    if (r == recorded.end() || o == ours.end() || r->second.kind.empty() || o->second.kind.empty() ||
        r->second.tokens != o->second.tokens)
      return false;
    checked.insert(word);
    std::set<std::string> its_own = o->second.own;
    its_own.insert(word);
    if (o->second.kind == "typedef" || o->second.kind == "const") {
      const Tokens declaration(o->second.tokens.begin() + 1, o->second.tokens.end());
      for (const auto& name : declarators(declaration)) its_own.insert(name);
    }
    if (!alike_in_both(o->second.tokens, its_own, recorded, ours, checked)) return false;
  }
  return true;
}

std::string_view simple_name(std::string_view type) {
  const auto colon = type.rfind("::");
  return colon == std::string_view::npos ? type : type.substr(colon + 2);
}

}  // namespace

bool defines_struct(std::string_view idl, std::string_view type) {
  const Definitions all = definitions(tokenize(idl));
  const auto it = all.find(simple_name(type));
  return it != all.end() && it->second.kind == "struct";
}

std::optional<std::vector<std::string>> appended_members(std::string_view recorded_idl,
                                                         std::string_view this_idl, std::string_view type) {
  type = simple_name(type);
  const Definitions recorded = definitions(tokenize(recorded_idl));
  const Definitions ours = definitions(tokenize(this_idl));
  const auto r = recorded.find(type);
  const auto o = ours.find(type);
  if (r == recorded.end() || o == ours.end() || r->second.kind != "struct" || o->second.kind != "struct")
    return std::nullopt;
  // What stands before the braces (its annotations, a base struct) must not change either.
  const Tokens r_head(r->second.tokens.begin(),
                      r->second.tokens.end() - static_cast<long>(r->second.body.size()) - 1);
  const Tokens o_head(o->second.tokens.begin(),
                      o->second.tokens.end() - static_cast<long>(o->second.body.size()) - 1);
  if (r_head != o_head) return std::nullopt;
  const auto r_members = members(r->second.body);
  const auto o_members = members(o->second.body);
  if (r_members.size() > o_members.size()) return std::nullopt;
  std::set<std::string> checked{std::string(type)};
  std::set<std::string> own = o->second.own;
  own.insert(std::string(type));
  if (!alike_in_both(r_head, own, recorded, ours, checked)) return std::nullopt;
  for (std::size_t k = 0; k < r_members.size(); ++k) {
    if (r_members[k] != o_members[k]) return std::nullopt;
    if (!alike_in_both(r_members[k], own, recorded, ours, checked)) return std::nullopt;
  }
  std::vector<std::string> appended;
  for (std::size_t k = r_members.size(); k < o_members.size(); ++k)
    for (const auto& name : declarators(o_members[k])) appended.push_back(name);
  return appended;
}

}  // namespace pf::mcap
