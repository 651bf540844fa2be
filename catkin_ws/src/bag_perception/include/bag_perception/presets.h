// Per-method presets: a method's strategy and every parameter it sets differently from the
// core defaults, as one YAML file in bag_perception/config/ (<name>.yaml). The nodelets
// (~preset), grasp_cli (--preset) and the Python tools read the same files, so a method's
// parameters have one place.
//
// Keys are the parameter names of parameters.h (numbers), `strategy` and `fusion_method`;
// any other key is refused.
#pragma once

#include <string>
#include <vector>

#include "bag_perception/parameters.h"

namespace bag_perception {

// The presets shipped with the package (its config/ folder).
std::string defaultPresetDirectory();

// A name (no '/' and no .yaml) is looked up as directory/<name>.yaml; anything else is a path.
std::string resolvePreset(const std::string& name_or_path, const std::string& directory);

// Names of the presets in directory, sorted.
std::vector<std::string> listPresets(const std::string& directory);

// Sets every key of the preset file on config. Empty string on success, otherwise what is
// wrong, naming the file and key (missing file, YAML error, unknown key, bad value).
std::string applyPresetFile(const std::string& path, PipelineConfig* config);
// The same for YAML text; source names it in messages.
std::string applyPresetText(const std::string& yaml, const std::string& source, PipelineConfig* config);

}  // namespace bag_perception
