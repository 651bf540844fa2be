// Per-method presets: a method's strategy and every parameter it sets differently from the
// core defaults, as one YAML file in bag_perception/config/ (<name>.yaml). The nodelets
// (~preset), grasp_cli (--preset) and the Python tools read the same files, so a method's
// parameters have one place.
//
// Keys are the parameter names of parameters.h (numbers), `strategy` and `fusion_method`,
// and a method's metadata (kMethodMetadataKeys: label, group, order, seal_attempts, reads,
// perception_of; bag_perception/methods.py reads them): their values are checked, and
// perception_of applies that method file's perception (same folder) in place of the file's
// own, which then holds metadata only. Any other key is refused, and so is a key given twice, a key that is not a plain name
// (`? [a, b]: 1`, `{a: 1}: 2`), a value that is not a single scalar, more than one YAML
// document, and a path that is not a regular file of at most kMaxPresetBytes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "bag_perception/parameters.h"

namespace bag_perception {

// A preset is a few dozen lines; the cap bounds what a wrong path (a log, /dev/zero) costs.
constexpr std::size_t kMaxPresetBytes = 64 * 1024;

// Keys of a method file that describe the method, not its perception.
constexpr const char* kMethodMetadataKeys[] = {"label", "group", "order", "seal_attempts", "reads", "perception_of"};

// The methods folder: $BAGPICK_METHODS_DIR when set and not empty (the same variable the
// Python tools read, bag_perception.methods), else `shipped`.
constexpr const char* kMethodsDirVariable = "BAGPICK_METHODS_DIR";
std::string methodsDirectory(const std::string& shipped);

// methodsDirectory() of the presets shipped with the package (its config/ folder).
std::string defaultPresetDirectory();

// A name (no '/' and no .yaml) is looked up as directory/<name>.yaml; anything else is a path.
std::string resolvePreset(const std::string& name_or_path, const std::string& directory);

// Names of the presets in directory, sorted.
std::vector<std::string> listPresets(const std::string& directory);

// Sets every key of the preset file on config. Empty string on success, otherwise what is
// wrong, naming the file, the key and its line (missing file, not a regular file, too
// large, YAML error, unknown, duplicate or non-scalar key, bad value); then config is left
// unchanged. Never throws, never blocks (a fifo is opened without waiting, then refused).
std::string applyPresetFile(const std::string& path, PipelineConfig* config);
// The same for YAML text; source names it in messages.
std::string applyPresetText(const std::string& yaml, const std::string& source, PipelineConfig* config);

}  // namespace bag_perception
