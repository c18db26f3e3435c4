#pragma once
// Files as every part reads and writes them: whole text files, atomic writes, folders, and where
// the repository's configs are. Errors are InputError naming the path.

#include <string>

namespace zimp {

// Whole file as text; InputError "PATH: cannot read (reason)" otherwise.
std::string read_text_file(const std::string& path);
// Writes text atomically (temp file + rename) so a crash never leaves half a file.
void write_text_file(const std::string& path, const std::string& text);
void make_directories(const std::string& path);

// The repository's datasets/configs folder: $ZIMP_CONFIG_DIR, else found from the binary's
// location (build tree or install), else ./datasets/configs.
std::string default_config_dir();

}  // namespace zimp
