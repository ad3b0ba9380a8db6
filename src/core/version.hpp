#pragma once
// Version and git commit of this build, for provenance. Defined in a file generated at
// configure time, so that a new commit recompiles one file, not the whole library.
namespace graincal {
const char* graincal_version();
const char* graincal_git_commit();
}  // namespace graincal
