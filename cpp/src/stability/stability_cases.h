// The numerical-stability cases: meshes and scenes at the extremes, run through every renderer
// and compared with the reference. One list, used by the C++ tests (which assert what must hold)
// and by `tetcast stability` (which writes the table of which renderer fails where).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "render/frame/image_compare.h"

namespace tetcast {

struct StabilityCase {
  std::string name;
  std::string description;
  std::string mesh;    // a synth: spec
  std::string scene;   // YAML
  // True where every renderer must meet the agreement criteria; false where the case may defeat
  // a published algorithm by design (it must still finish, with its lost rays counted).
  bool must_agree;
  // Images are compared after averaging blocks of this many pixels squared: a 16384 x 16384
  // reference (4 GiB as float RGBA) is not kept beside the image under test, only its 1024 x 1024
  // block means are.
  int compare_block = 1;
  // Too large for the unit tests (seconds to minutes, gigabytes): run by `tetcast stability`
  // (the workflow's stability table) only.
  bool large = false;
  // True where the reference covers no pixel (opacity above 0.01 nowhere) by design: the mesh is
  // outside the view, or nearly transparent. Agreement there means the renderer leaves the image
  // as clear as the reference does; anywhere else a reference that covers nothing is a broken case
  // (it would let every renderer agree trivially), so agreement requires it to cover some pixel.
  bool reference_empty = false;
};

const std::vector<StabilityCase>& StabilityCases();

struct StabilityResult {
  std::string case_name, algorithm, precision, degenerate;
  bool completed = false;
  bool refused = false;  // the memory estimate exceeded the limit: not rendered, not a failure
  std::string failure;  // exception message when not completed (the refusal's message when refused)
  uint64_t rays = 0, rays_lost = 0, degenerate_events = 0, face_crossings = 0;
  uint64_t step_bounded = 0;  // walks abandoned at the step bound (degenerate["step_bound"])
  ImageError error;
  double frame_seconds = 0;
  std::size_t bytes_total = 0;          // tracked bytes (ledger peak), without the frame buffer
  std::size_t estimate_bytes = 0;       // render/frame/memory_estimate.h, frame buffer included
  std::size_t memory_limit = 0;
  std::size_t peak_rss_bytes = 0;       // the process's peak RSS during the frame (reset before it)
  int compare_block = 1;
  bool agrees = false;  // the agreement criteria of the correctness tests
};

// Runs one case with one renderer; overrides are extra scene settings ("precision=double", ...).
// The reference image is rendered once per case and cached by the caller through `reference`.
// A case whose estimated bytes exceed `memory_limit` is refused before anything is allocated.
StabilityResult RunStabilityCase(const StabilityCase& c, const std::string& algorithm,
                                 const std::vector<std::string>& overrides, std::size_t memory_limit);
StabilityResult RunStabilityCase(const StabilityCase& c, const std::string& algorithm,
                                 const std::vector<std::string>& overrides);  // DefaultMemoryLimit()

// Mean of each block x block square of pixels (partial blocks at the right and bottom edges).
Image BlockMeans(const Image& image, int block);

// The agreement criteria (RMSE < 0.5/255, >= 99.9% within 2/255, no covered pixel left empty),
// and the reference covers some pixel, or none where the case declares it empty.
bool MeetsAgreement(const ImageError& e, bool reference_empty);

std::string StabilityCsvHeader();
std::string StabilityCsvRow(const StabilityResult& r);

}  // namespace tetcast
