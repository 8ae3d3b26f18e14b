// Writing a whole file so that no reader, and no crash, ever sees it half written: the bytes go
// to a uniquely named temporary file in the same folder, which is then renamed over the target.
#pragma once

#include <string>

namespace motron {

// Throws motron::Error naming `path` on failure; the temporary file is removed.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace motron
