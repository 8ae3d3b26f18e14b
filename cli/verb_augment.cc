// motron-sim augment SPEC.yaml --out DIR [--format mclip|npz|bvh] [--set field=value ...]
// An augmented training set from mocap files (motron/scenarios/augment/augment.h,
// docs/augmentation.md): mirroring, rotation about the vertical, time scaling and stored
// occlusion masks.
#include <cstdio>
#include <iostream>

#include "motron/scenarios/augment/augment.h"
#include "verbs.h"

namespace motron::cli {

namespace {

struct AugmentArgs {
  std::string spec, out, format = "mclip";
  std::vector<std::string> overrides;
};

}  // namespace

void add_augment_verb(CLI::App& app) {
  auto a = std::make_shared<AugmentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "augment",
      "Write an augmented training set (transformed clips and occlusion masks) for train_data");
  cmd->add_option("spec", a->spec, "Augmentation spec (configs/augment_*.yaml)")->required();
  cmd->add_option("--out", a->out, "Output folder (replaced atomically)")->required();
  cmd->add_option("--set", a->overrides, "Override a spec field, e.g. --set copies=4 (repeatable)");
  cmd->add_option("--format", a->format,
                  "Clip file format: mclip (default; what train reads), npz (NumPy arrays with "
                  "the mask inside, for Python) or bvh (with mask CSVs)")
      ->check(CLI::IsMember({"mclip", "npz", "bvh"}));
  cmd->callback([a] {
    scenarios::AugmentSpec spec = scenarios::load_augment_spec(a->spec, a->overrides);
    spec.format = scenarios::parse_augment_format(a->format);
    const scenarios::AugmentResult r = scenarios::write_augmented_set(spec, a->out, &std::cerr);
    std::printf("augment: %zu clips (%s), %lld frames, mean occluded fraction %.3f; set in %s\n",
                r.items.size(), a->format.c_str(), static_cast<long long>(r.frames),
                r.occluded_fraction, a->out.c_str());
  });
}

}  // namespace motron::cli
