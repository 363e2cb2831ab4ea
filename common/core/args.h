// Command-line parsing shared by every svr tool: positionals, --name value, --flag, and the
// one-letter form -o value (option "o").
// Unknown options and missing or malformed values are svr::Error with a line that says what
// to type instead.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace svr {

class Args {
public:
    // `flags` are options without a value (--help, --quiet); every other --name takes one value
    // (--name value or --name=value).
    Args(int argc, const char* const* argv, std::set<std::string> flags = {});

    const std::vector<std::string>& positionals() const { return mPositionals; }
    bool has(const std::string& name) const;
    bool flag(const std::string& name) const { return has(name); }

    std::string str(const std::string& name, const std::string& fallback) const;
    std::optional<std::string> optionalStr(const std::string& name) const;
    std::string required(const std::string& name) const;
    std::int64_t integer(const std::string& name, std::int64_t fallback) const;
    double number(const std::string& name, double fallback) const;
    // --name on|off; svr::Error for anything else.
    bool onOff(const std::string& name, bool fallback) const;

    // Throws unless every option given is in `known` (flags included).
    void allowOnly(const std::set<std::string>& known) const;

private:
    std::vector<std::string> mPositionals;
    std::map<std::string, std::string> mOptions;
};

// "256x256x108" -> {256, 256, 108}; "0.9x0.9x1.5" for doubles. Throws svr::Error naming `what`.
std::vector<std::int64_t> parseIntList(const std::string& text, std::size_t count, const std::string& what);
std::vector<double> parseNumberList(const std::string& text, std::size_t count, const std::string& what);
// Strict whole-string conversions; throw svr::Error naming `what`.
std::int64_t parseInteger(const std::string& text, const std::string& what);
double parseNumber(const std::string& text, const std::string& what);

} // namespace svr
