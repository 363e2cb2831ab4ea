#include "core/error.h"

#include <cerrno>
#include <cstring>

namespace svr {

Error fileError(const std::string& path, const std::string& message) {
    return Error(path + ": " + message);
}

std::string errnoText() { return std::strerror(errno); }

} // namespace svr
