// Strict reading of JSON values for everything that takes JSON from outside (the view JSON, the
// stream's messages, the HTTP render request): each check throws svr::Error "WHAT: KEY ..." with
// one line saying what was wrong, so no nlohmann::json exception, non-finite number, integer
// written as a float or out of range (2^64 is not wrapped, a negative not read as unsigned) or
// unknown key gets further.
#pragma once

#include <cstdint>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "core/vec.h"

namespace svr::json_checks {

using nlohmann::json;

[[noreturn]] void fail(const std::string& what, const std::string& message);

double number(const json& j, const std::string& what, const std::string& key);
float number(const json& j, const std::string& what, const std::string& key, double lo, double hi);
std::int64_t integer(const json& j, const std::string& what, const std::string& key,
                     std::int64_t lo, std::int64_t hi);
bool boolean(const json& j, const std::string& what, const std::string& key);
std::string string(const json& j, const std::string& what, const std::string& key,
                   std::size_t maxLength);
const json& array(const json& j, const std::string& what, const std::string& key,
                  std::size_t maxSize);
Vec3 vec3(const json& j, const std::string& what, const std::string& key);
// `j` must be an object whose keys are all in `known`.
void onlyKeys(const json& j, const std::string& what, const std::string& name,
              const std::set<std::string>& known);

} // namespace svr::json_checks
