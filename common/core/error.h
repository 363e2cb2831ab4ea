// User-facing errors: one line that names what failed and what to do, thrown and caught at the
// edge of each tool (a non-zero exit) or session (an error reply). Never exit() below main().
#pragma once

#include <stdexcept>
#include <string>

namespace svr {

// An error in what the user gave (a file, an option, a message). The message is complete
// on its own: "FILE: problem".
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Builds "path: message" so every error names its file.
Error fileError(const std::string& path, const std::string& message);

// The current errno as text ("No such file or directory").
std::string errnoText();

} // namespace svr
