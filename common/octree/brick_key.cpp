#include "octree/brick_key.h"

#include <cstring>
#include <string>

#include "core/error.h"

namespace svr {

const char* toString(Method method) {
    switch (method) {
    case Method::Split: return "split";
    case Method::Nearest: return "nearest";
    case Method::Linear: return "linear";
    }
    return "?";
}

Method parseMethod(const char* text) {
    if (std::strcmp(text, "split") == 0) return Method::Split;
    if (std::strcmp(text, "nearest") == 0) return Method::Nearest;
    if (std::strcmp(text, "linear") == 0) return Method::Linear;
    throw Error(std::string("unknown method '") + text + "' (use split, nearest or linear)");
}

} // namespace svr
