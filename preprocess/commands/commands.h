// The subcommands of svr-preprocess. Each takes argv after the subcommand name and returns the
// process exit code; errors are thrown as svr::Error and printed by main.
#pragma once

namespace svr::preprocess {

int infoCommand(int argc, const char* const* argv);    // info FILE|DATASET_DIR
int phantomCommand(int argc, const char* const* argv); // phantom NAME --size WxHxD -o FILE
int buildCommand(int argc, const char* const* argv);   // build INPUT -o DATASET_DIR
int verifyCommand(int argc, const char* const* argv);  // verify DATASET_DIR

} // namespace svr::preprocess
