#include "motron/sim/evaluation_run.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "evaluation_tables.h"
#include "motron/clip_io.h"
#include "motron/error.h"
#include "motron/eval/baselines.h"
#include "motron/eval/evaluator.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/io/number_text.h"
#include "motron/metrics/metric_table.h"
#include "motron/model/checkpoint.h"
#include "motron/sim/eval_data.h"

namespace motron::sim {

namespace {

std::string fmt_number(double v) {
  return format_g(v, 6);
}

// Refuses contradictory options; returns whether --occluded-input matters (occluded joints of a
// Motron model), warning when it was given without effect.
bool check_options(const EvaluationOptions& a) {
  if (a.checkpoint.empty() && !a.baselines_only)
    throw Error("evaluate: --checkpoint is required (or --baselines-only)");
  if (a.samples < 0 || a.samples == 1) throw Error("--samples must be 0 or at least 2");
  if (!(a.occlusion >= 0 && a.occlusion <= 1)) throw Error("--occlusion must be in [0, 1]");
  if (int(a.occlusion > 0) + int(!a.occlude_joints.empty()) + int(a.stored_masks) > 1)
    throw Error("evaluate: give one of --occlusion, --occlude-joints and --stored-masks");
  const bool occluded_input_used =
      (a.occlusion > 0 || !a.occlude_joints.empty() || a.stored_masks) && !a.baselines_only &&
      !a.checkpoint.empty();
  if (a.occluded_input != "identity" && !occluded_input_used)
    std::fprintf(stderr,
                 "evaluate: --occluded-input has no effect without --occlusion and a "
                 "Motron checkpoint\n");
  return occluded_input_used;
}

// The model's rate, history and horizon: from the checkpoint, or without one from the options.
struct ModelSetup {
  std::unique_ptr<Checkpoint> ckpt;  // null without --checkpoint
  double fps = 0;
  int history = 0, horizon = 0;
};

ModelSetup resolve_model(const EvaluationOptions& a) {
  ModelSetup m;
  m.fps = a.fps;
  m.history = a.history;
  int max_horizon = 0;
  if (!a.checkpoint.empty()) {
    m.ckpt = std::make_unique<Checkpoint>(load_checkpoint(a.checkpoint));
    m.fps = m.ckpt->model.fps;
    m.history = m.ckpt->model.history;
    max_horizon = m.ckpt->model.horizon;
  }
  if (!(m.fps > 0)) throw Error("--fps must be positive");
  if (m.history < 2) throw Error("--history must be at least 2");
  const double horizon_ms =
      a.horizon_ms > 0 ? a.horizon_ms : (max_horizon > 0 ? max_horizon * 1000.0 / m.fps : 1000.0);
  m.horizon = int(std::lround(horizon_ms * m.fps / 1000.0));
  if (m.horizon < 1) throw Error("--horizon-ms is shorter than one frame");
  if (max_horizon > 0 && m.horizon > max_horizon && !a.baselines_only)
    throw Error("--horizon-ms " + std::to_string(horizon_ms) + " is longer than the model's " +
                std::to_string(max_horizon) + " steps");
  return m;
}

EvalData load_data(const EvaluationOptions& a, const ModelSetup& m) {
  std::fprintf(stderr, "evaluate: loading %s (%s) at %g Hz, history %d, horizon %d steps\n",
               a.data.c_str(), a.protocol.c_str(), m.fps, m.history, m.horizon);
  EvalData data = load_eval_data(a.data, a.protocol, m.fps, m.history, m.horizon);
  for (const std::string& missing : data.missing)
    std::fprintf(stderr,
                 "evaluate: %s: no file (its draws come from the other subaction, or the "
                 "action is skipped)\n",
                 missing.c_str());
  if (m.ckpt)
    for (size_t c = 0; c < data.clips.size(); ++c)
      require_skeleton(*m.ckpt, data.clips[c]->skeleton, data.clip_paths[c]);
  return data;
}

// The scored forecasters: Motron (with a checkpoint, unless --baselines-only) first, then the
// baselines. Holds them, so it stays where it was built.
struct Forecasters {
  ZeroVelocityForecaster zero_velocity;
  ConstantVelocityForecaster constant_velocity;
  std::unique_ptr<MotronPoseForecaster> motron;
  std::vector<const PoseForecaster*> list = {&zero_velocity, &constant_velocity};

  Forecasters(const EvaluationOptions& a, const ModelSetup& m) {
    if (m.ckpt && !a.baselines_only) {
      motron = std::make_unique<MotronPoseForecaster>(model_from_checkpoint(*m.ckpt, a.checkpoint),
                                                      m.ckpt->skeleton, m.history, m.horizon);
      if (a.sign_rule == "first-frame") motron->set_sign_rule(SignRule::kFirstFrame);
      if (a.occluded_input == "last-seen")
        motron->set_occluded_input(OccludedInput::kHoldLastVisible);
      if (a.no_calibration) motron->set_noise_scales({}, {});
      list.insert(list.begin(), motron.get());
    } else if (a.samples > 0) {
      std::fprintf(stderr, "evaluate: --samples needs a Motron checkpoint; ignored\n");
    }
  }
  Forecasters(const Forecasters&) = delete;
  Forecasters& operator=(const Forecasters&) = delete;
};

// The history occlusion of the options, said on standard error.
void set_occlusion(const EvaluationOptions& a, const ModelSetup& m, const EvalData& data,
                   EvalOptions* opt) {
  opt->occlusion_rate = a.occlusion;
  opt->occlusion_history = m.history;  // the model's H (or --history): the stretch training draws
  // Its own stream, so that turning occlusion on does not change the sampled futures' seeds.
  opt->occlusion_seed = window_seed(a.seed, 0x6F63636C75646564ull);
  opt->occluded_joints = a.occlude_joints;
  opt->occluded_frames = a.occluded_frames;
  if (a.stored_masks) {
    opt->stored_masks = data.mask_pointers();
    if (opt->stored_masks.empty())
      throw Error("evaluate: --stored-masks: no clip of " + a.data +
                  " has a stored mask (make the set with motron-sim augment)");
    size_t with = 0;
    double hidden = 0;
    for (const VisibilityMask* mask : opt->stored_masks)
      if (mask) ++with, hidden += mask->occluded_fraction();
    std::fprintf(stderr,
                 "evaluate: history occlusion: the stored masks of %zu of %zu clips (mean "
                 "occluded fraction %.3f, static joints included)\n",
                 with, opt->stored_masks.size(), hidden / double(with));
  }
  if (!a.occlude_joints.empty())
    std::fprintf(stderr, "evaluate: history occlusion: %zu joints over all %d history frames\n",
                 a.occlude_joints.size(), m.history);
  if (a.occlusion > 0)
    std::fprintf(stderr,
                 "evaluate: history occlusion: each dynamic joint with probability %g over the "
                 "last k ~ U{1..%d} frames (node dropout, spec 12.4)\n",
                 a.occlusion, m.history);
}

// Scores every window, with a progress count on a terminal.
MetricTable score(const EvaluationOptions& a, const ModelSetup& m, const EvalData& data,
                  const Forecasters& forecasters) {
  EvalOptions opt;
  opt.steps = m.horizon;
  opt.samples = a.samples;
  opt.seed = a.seed;
  set_occlusion(a, m, data, &opt);
  // The root position error is the position branch's metric: scored when the model has one
  // (the baselines alongside, on the same windows), and for the baselines alone without a
  // checkpoint. A model without the branch holds the root, which is the hold-still baseline.
  opt.root_position = m.ckpt ? m.ckpt->model.position : true;
  MetricTable table;
  const size_t total = data.windows.size();
  const bool tty = isatty(2);
  evaluate_windows(data.clip_pointers(), data.windows, forecasters.list, opt, &table,
                   [total, tty](size_t done, size_t) {
                     if (tty && (done % 64 == 0 || done == total))
                       std::fprintf(stderr, "\revaluate: %zu / %zu windows", done, total);
                     if (done == total)
                       std::fprintf(stderr, "%sevaluate: %zu windows scored\n", tty ? "\n" : "",
                                    total);
                   });
  return table;
}

// metrics.csv and metrics.json (with what was run) in --out.
void write_metrics(const EvaluationOptions& a, const ModelSetup& m, const EvalData& data,
                   const std::vector<MetricRow>& rows, bool occluded_input_used) {
  const Checkpoint* ckpt = m.ckpt.get();
  std::filesystem::create_directories(a.out);
  const std::vector<std::pair<std::string, std::string>> info = {
      {"protocol", a.protocol},
      {"data", a.data},
      {"checkpoint", a.checkpoint},
      {"fps", fmt_number(m.fps)},
      {"history", std::to_string(m.history)},
      {"horizon_steps", std::to_string(m.horizon)},
      {"samples", std::to_string(a.samples)},
      {"seed", std::to_string(a.seed)},
      {"occlusion_rate", fmt_number(a.occlusion)},
      {"occlusion", a.stored_masks              ? "stored masks"
                    : !a.occlude_joints.empty() ? "fixed joints"
                    : a.occlusion > 0           ? "node dropout"
                                                : "none"},
      {"occluded_input", occluded_input_used ? a.occluded_input : "n/a"},
      {"occluded_start", ckpt && !a.baselines_only ? ckpt->model.occluded_start : "n/a"},
      {"calibrated", !ckpt || a.baselines_only                  ? "n/a"
                     : a.no_calibration                         ? "no (--no-calibration)"
                     : ckpt->model.rotation_noise_scale.empty() ? "no"
                                                                : "yes"},
      {"windows", std::to_string(data.windows.size())},
      {"average", data.average_over_actions ? "mean of per-action means" : "mean over windows"}};
  write_file_atomically(a.out + "/metrics.csv", metric_rows_to_csv(rows));
  write_file_atomically(a.out + "/metrics.json", metric_rows_to_json(rows, info));
  std::printf("\nwrote %s/metrics.csv and metrics.json (%zu rows)\n", a.out.c_str(), rows.size());
}

}  // namespace

void run_evaluation(const EvaluationOptions& a) {
  const bool occluded_input_used = check_options(a);
  const ModelSetup m = resolve_model(a);
  const EvalData data = load_data(a, m);
  const Forecasters forecasters(a, m);
  const MetricTable table = score(a, m, data, forecasters);
  const MetricTable::Average avg = data.average_over_actions ? MetricTable::Average::kOverActions
                                                             : MetricTable::Average::kOverWindows;
  print_tables(table, m.fps, table_steps(m.fps, m.horizon), avg, data.windows.size());
  write_metrics(a, m, data, table.rows(m.fps, avg), occluded_input_used);
}

}  // namespace motron::sim
