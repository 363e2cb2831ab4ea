#include "core/args.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace svr {

Args::Args(int argc, const char* const* argv, std::set<std::string> flags) {
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        // --name, and the one-letter short form -o (its name is "o").
        const bool longOption = arg.size() > 2 && arg[0] == '-' && arg[1] == '-';
        const bool shortOption = arg.size() == 2 && arg[0] == '-' && std::isalpha((unsigned char)arg[1]);
        if (longOption || shortOption) {
            std::string name = arg.substr(longOption ? 2 : 1);
            auto eq = name.find('=');
            if (eq != std::string::npos) {
                mOptions[name.substr(0, eq)] = name.substr(eq + 1);
            } else if (flags.count(name)) {
                mOptions[name] = "1";
            } else {
                if (i + 1 >= argc) throw Error("option --" + name + " needs a value");
                mOptions[name] = argv[++i];
            }
        } else {
            mPositionals.push_back(arg);
        }
    }
}

bool Args::has(const std::string& name) const { return mOptions.count(name) != 0; }

std::string Args::str(const std::string& name, const std::string& fallback) const {
    auto it = mOptions.find(name);
    return it == mOptions.end() ? fallback : it->second;
}

bool Args::onOff(const std::string& name, bool fallback) const {
    auto it = mOptions.find(name);
    if (it == mOptions.end()) return fallback;
    if (it->second != "on" && it->second != "off")
        throw Error("--" + name + " must be on or off, not '" + it->second + "'");
    return it->second == "on";
}

std::optional<std::string> Args::optionalStr(const std::string& name) const {
    auto it = mOptions.find(name);
    if (it == mOptions.end()) return std::nullopt;
    return it->second;
}

std::string Args::required(const std::string& name) const {
    auto it = mOptions.find(name);
    if (it == mOptions.end()) throw Error("missing option --" + name);
    return it->second;
}

std::int64_t Args::integer(const std::string& name, std::int64_t fallback) const {
    auto it = mOptions.find(name);
    return it == mOptions.end() ? fallback : parseInteger(it->second, "--" + name);
}

double Args::number(const std::string& name, double fallback) const {
    auto it = mOptions.find(name);
    return it == mOptions.end() ? fallback : parseNumber(it->second, "--" + name);
}

void Args::allowOnly(const std::set<std::string>& known) const {
    for (const auto& [name, value] : mOptions)
        if (!known.count(name)) throw Error("unknown option --" + name + " (see --help)");
}

std::int64_t parseInteger(const std::string& text, const std::string& what) {
    if (text.empty()) throw Error(what + ": expected an integer, got nothing");
    errno = 0;
    char* end = nullptr;
    long long v = std::strtoll(text.c_str(), &end, 10);
    if (errno != 0 || end == text.c_str() || *end != 0)
        throw Error(what + ": '" + text + "' is not an integer");
    return v;
}

double parseNumber(const std::string& text, const std::string& what) {
    if (text.empty()) throw Error(what + ": expected a number, got nothing");
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(text.c_str(), &end);
    if (errno != 0 || end == text.c_str() || *end != 0 || !std::isfinite(v))
        throw Error(what + ": '" + text + "' is not a finite number");
    return v;
}

static std::vector<std::string> splitOn(const std::string& text, char sep) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : text) {
        if (c == sep) {
            parts.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    parts.push_back(cur);
    return parts;
}

std::vector<std::int64_t> parseIntList(const std::string& text, std::size_t count, const std::string& what) {
    auto parts = splitOn(text, text.find(',') != std::string::npos ? ',' : 'x');
    if (parts.size() != count)
        throw Error(what + ": expected " + std::to_string(count) + " values like 256x256x108, got '" + text + "'");
    std::vector<std::int64_t> out;
    for (auto& p : parts) out.push_back(parseInteger(p, what));
    return out;
}

std::vector<double> parseNumberList(const std::string& text, std::size_t count, const std::string& what) {
    auto parts = splitOn(text, text.find(',') != std::string::npos ? ',' : 'x');
    if (parts.size() != count)
        throw Error(what + ": expected " + std::to_string(count) + " values like 0.9x0.9x1.5, got '" + text + "'");
    std::vector<double> out;
    for (auto& p : parts) out.push_back(parseNumber(p, what));
    return out;
}

} // namespace svr
