#include "common/json/untrusted_json.h"

#include "absl/strings/str_cat.h"

namespace altpilot::json {

int NestingDepth(std::string_view text, int max_depth) {
  int depth = 0;
  int deepest = 0;
  bool in_string = false;
  bool escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    switch (c) {
      case '"': in_string = true; break;
      case '{':
      case '[':
        if (++depth > deepest) {
          deepest = depth;
          if (deepest > max_depth) return deepest;
        }
        break;
      case '}':
      case ']':
        if (depth > 0) --depth;
        break;
      default: break;
    }
  }
  return deepest;
}

absl::StatusOr<nlohmann::json> ParseUntrustedJson(std::string_view text, std::string_view what, int max_depth) {
  if (NestingDepth(text, max_depth) > max_depth) {
    return absl::InvalidArgumentError(
        absl::StrCat(std::string(what), " is nested more than ", max_depth, " levels deep (objects and arrays)"));
  }
  nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) {
    // Parse again for the position and reason only (the error path; the text is known to be shallow).
    std::string reason = "is not JSON";
    try {
      const nlohmann::json again = nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::exception& e) {
      reason = absl::StrCat("is not JSON (", e.what(), ")");
    }
    return absl::InvalidArgumentError(absl::StrCat(std::string(what), " ", reason));
  }
  return doc;
}

const nlohmann::json* Member(const nlohmann::json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

std::string DumpLenient(const nlohmann::json& value, int indent) {
  return value.dump(indent, ' ', /*ensure_ascii=*/false, nlohmann::json::error_handler_t::replace);
}

}  // namespace altpilot::json
