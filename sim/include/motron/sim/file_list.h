// Listing the files of a folder by name ending: the data sets' clips (.bvh.gz of Bandai, .txt.gz
// of H3.6M), evaluation folders and the demo clips are all found this way.
#pragma once

#include <string>
#include <vector>

namespace motron::sim {

// True if `name` ends in `suffix` and is longer than it (a name, not just an ending).
bool ends_with(const std::string& name, const std::string& suffix);

// The endings of the clip files the importers read (sim::import_clip): BVH, H3.6M expmap text,
// each optionally gzipped, and the binary clip format.
const std::vector<std::string>& clip_file_suffixes();

// The regular files in `dir` (and, when `recursive`, in its subfolders) whose name ends in one of
// `suffixes` and is longer than it, as paths under `dir`, sorted. The match is on the whole
// ending: ".bvh.gz" does not match "a.bvh", nor ".bvh" "a.bvh.gz". Throws motron::Error naming
// `dir` when it is not a folder.
std::vector<std::string> files_with_suffix(const std::string& dir,
                                           const std::vector<std::string>& suffixes,
                                           bool recursive = true);

}  // namespace motron::sim
