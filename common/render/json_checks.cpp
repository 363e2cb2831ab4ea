#include "render/json_checks.h"

#include <cmath>

#include "core/error.h"

namespace svr::json_checks {

[[noreturn]] void fail(const std::string& what, const std::string& message) {
    throw fileError(what, message);
}

double number(const json& j, const std::string& what, const std::string& key) {
    if (!j.is_number()) fail(what, key + " must be a number");
    double v = j.get<double>();
    if (!std::isfinite(v)) fail(what, key + " must be finite");
    return v;
}

float number(const json& j, const std::string& what, const std::string& key, double lo, double hi) {
    double v = number(j, what, key);
    if (v < lo || v > hi)
        fail(what, key + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]");
    return float(v);
}

// Integers must be written as integers and fit: 2^64 (parsed as a float) and negatives are
// rejected rather than wrapped.
std::int64_t integer(const json& j, const std::string& what, const std::string& key,
                     std::int64_t lo, std::int64_t hi) {
    if (!j.is_number_integer()) fail(what, key + " must be an integer");
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > std::uint64_t(hi))
        fail(what, key + " is too large (at most " + std::to_string(hi) + ")");
    std::int64_t v = j.get<std::int64_t>();
    if (v < lo || v > hi)
        fail(what, key + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]");
    return v;
}

std::string string(const json& j, const std::string& what, const std::string& key,
                   std::size_t maxLength) {
    if (!j.is_string()) fail(what, key + " must be a string");
    std::string s = j.get<std::string>();
    if (s.size() > maxLength)
        fail(what, key + " is longer than " + std::to_string(maxLength) + " bytes");
    return s;
}

bool boolean(const json& j, const std::string& what, const std::string& key) {
    if (!j.is_boolean()) fail(what, key + " must be true or false");
    return j.get<bool>();
}

const json& array(const json& j, const std::string& what, const std::string& key,
                  std::size_t maxSize) {
    if (!j.is_array()) fail(what, key + " must be an array");
    if (j.size() > maxSize)
        fail(what, key + " has " + std::to_string(j.size()) + " entries (at most " +
                       std::to_string(maxSize) + ")");
    return j;
}

Vec3 vec3(const json& j, const std::string& what, const std::string& key) {
    if (!j.is_array() || j.size() != 3) fail(what, key + " must be an array of 3 numbers");
    return Vec3(float(number(j[0], what, key)), float(number(j[1], what, key)),
                float(number(j[2], what, key)));
}

void onlyKeys(const json& j, const std::string& what, const std::string& name,
              const std::set<std::string>& known) {
    if (!j.is_object()) fail(what, name + " must be an object");
    for (auto it = j.begin(); it != j.end(); ++it)
        if (!known.count(it.key())) fail(what, "unknown key '" + it.key() + "' in " + name);
}

} // namespace svr::json_checks
