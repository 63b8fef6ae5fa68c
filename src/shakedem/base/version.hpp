// The program's version: the project's number (CMake's project()) and the
// commit's `git describe` at configure time. Defined in one generated file
// (build/.../generated/version.cpp, from cmake/version.cpp.in), so that a new
// commit recompiles that file alone.
#pragma once

namespace shakedem {

const char* version_number();  // "0.1.0"
const char* git_describe();    // "01c861c", "01c861c-dirty", ...

}  // namespace shakedem
