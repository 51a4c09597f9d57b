#pragma once

#include <string>

namespace graspless {

// The project version (CMake's project(VERSION)), e.g. "0.2.0".
const char* version();
// The git revision the build was configured from ("unknown" outside a git checkout; "-dirty"
// when the work tree had uncommitted changes then).
const char* git_revision();
// "0.2.0 (abc123def456)": what files record as the writer.
std::string version_string();

}  // namespace graspless
