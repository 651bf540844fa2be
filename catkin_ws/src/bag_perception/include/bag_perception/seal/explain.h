// The reasons text of a seal_aware candidate.
#pragma once

#include <string>

#include "bag_perception/seal/candidate.h"
#include "bag_perception/seal/config.h"

namespace bag_perception {
namespace seal {

// A valid candidate: the numbers behind its score; else every limit it broke, with the
// value and the limit. footprint = cup radius + edge margin (m).
std::string describe(const SealAwareTerms& terms, const Verdict& verdict, int neighbours, float footprint,
                     const SealAwareConfig& config);

}  // namespace seal
}  // namespace bag_perception
