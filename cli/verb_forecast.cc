// motron-sim forecast --checkpoint FILE --clip FILE --frame K [--out FILE]: the options of
// sim::run_forecast (motron/sim/forecast_run.h).
//
// Runs Motron on the H frames of a clip that end at frame K (the present, at the model's rate)
// and writes the whole output distribution as JSON (spec 5.1): pi; per step, node and mode the
// mean quaternion (w, x, y, z) and the 3x3 left-tangent covariance Sigma_t in the parent frame;
// the W-Mean per step and node; and, for position models, the root position mean and covariance
// per step and mode (metres, world frame).
#include <memory>

#include "motron/sim/forecast_run.h"
#include "verbs.h"

namespace motron::cli {

void add_forecast_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "forecast", "Forecast from one clip frame and write Motron's output distribution as JSON");
  auto a = std::make_shared<sim::ForecastOptions>();
  cmd->add_option("--checkpoint", a->checkpoint, "Motron checkpoint")->required();
  cmd->add_option("--clip", a->clip, "Mocap clip (.bvh[.gz], .txt[.gz], .mclip)")->required();
  cmd->add_option("--frame", a->frame,
                  "Present frame K at the model's rate (the history ends there)")
      ->required();
  cmd->add_option("--out", a->out, "JSON file to write (default: standard output)");
  cmd->callback([a] { sim::run_forecast(*a); });
}

}  // namespace motron::cli
