// motron-sim evaluate --checkpoint FILE --data DIR --protocol P [--samples N] [--seed S] --out DIR
//
// Scores Motron (W-Mean, ML-mode, best-of-3/5, NLL and, with --samples, KDE-NLL/APD/ADE/FDE) and
// the zero-velocity and constant-velocity baselines on the test windows of a protocol (spec 8),
// prints per-action tables and writes metrics.csv / metrics.json (long form) into --out. For a
// model with the position branch (and without a checkpoint) it also scores the root position
// error root_error_m of W-Mean, ML-mode, best-of-N and the baselines (zero velocity = the root
// holds still, constant velocity = the root moves on at its last velocity).
// With --occlusion P the history of every window is occluded by the node-dropout process of
// training (validation "with occlusion", history_occlusion.h); with --stored-masks by the masks
// an augmented set stores with its clips (line of sight, for example).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include <unistd.h>

#include "eval_data.h"
#include "motron/clip_io.h"
#include "motron/error.h"
#include "motron/eval/baselines.h"
#include "motron/eval/evaluator.h"
#include "motron/eval/motron_forecaster.h"
#include "motron/metrics/metric_table.h"
#include "motron/model/checkpoint.h"
#include "verbs.h"

namespace motron::cli {

namespace {

std::string fmt_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

struct EvaluateArgs {
  std::string checkpoint, data, protocol, out;
  int samples = 0;
  unsigned long long seed = 0;
  bool baselines_only = false;
  std::string sign_rule = "present-frame";
  double fps = 25.0;
  int history = 50;
  double horizon_ms = 0.0;
  double occlusion = 0.0;
  std::vector<std::string> occlude_joints;  // a fixed set over the whole history
  int occluded_frames = -1;
  std::string occluded_input = "identity";
  bool stored_masks = false;    // the data's stored masks (an augmented set)
  bool no_calibration = false;  // sample without the checkpoint's noise factors
};

// The reported horizons of spec 8 (80 ... 1000 ms), as steps at the model's rate.
std::vector<int> table_steps(double fps, int horizon) {
  std::vector<int> steps;
  for (double ms : {80.0, 160.0, 320.0, 400.0, 560.0, 720.0, 880.0, 1000.0}) {
    const int s = int(std::lround(ms * fps / 1000.0));
    if (s >= 1 && s <= horizon && (steps.empty() || steps.back() != s)) steps.push_back(s);
  }
  if (steps.empty()) steps.push_back(horizon);
  return steps;
}

const char* metric_label(const std::string& m) {
  if (m == "mae_l2") return "MAE-L2 (rad, ZYX Euler, joints 1..J-1)";
  if (m == "mpjpe_mm") return "MPJPE (mm, all joints, root rotation ignored)";
  if (m == "nll") return "NLL (-log p per step, mean over nodes)";
  if (m == "kde_nll") return "KDE-NLL (sum over movable joints, clipped at 20)";
  if (m == "apd") return "APD (m)";
  if (m == "ade") return "ADE (m)";
  if (m == "fde") return "FDE (m)";
  if (m == "angle_error_rad_visible") return "Joint angle error of visible joints (rad, geodesic)";
  if (m == "angle_error_rad_occluded")
    return "Joint angle error of occluded joints (rad, geodesic)";
  if (m == "rotation_std_rad_visible") return "Predicted rotation std of visible joints (rad)";
  if (m == "rotation_std_rad_occluded") return "Predicted rotation std of occluded joints (rad)";
  if (m.rfind("coverage_", 0) == 0 || m.rfind("root_coverage_", 0) == 0) {
    // Coverage of the sample balls (motron/metrics/coverage.h), built once per metric name.
    static std::map<std::string, std::string> labels;
    std::string& l = labels[m];
    if (l.empty()) {
      const bool root = m[0] == 'r';
      std::string rest = m.substr(root ? 14 : 9);
      std::string group = " (all movable joints)";
      for (const char* g : {"_visible", "_occluded"})
        if (rest.size() > std::strlen(g) &&
            rest.compare(rest.size() - std::strlen(g), std::string::npos, g) == 0) {
          group = std::string(" (") + (g + 1) + " joints: position " +
                  (g[1] == 'v' ? "depends on no" : "depends on an") + " occluded rotation)";
          rest.resize(rest.size() - std::strlen(g));
        }
      if (root) group = " (root position, world)";
      if (rest.rfind("radius_90", 0) == 0)
        l = "Mean radius of the 90 % sample ball" + group + (root ? ", m" : ", mm");
      else
        l = "Coverage of the " + rest + " % sample ball around the sample mean" + group +
            ": share of truths inside";
    }
    return l.c_str();
  }
  if (m == "root_error_m")
    return "Root position error (m, world; zero_velocity = hold still, constant_velocity = last "
           "velocity)";
  return "";
}

void print_tables(const MetricTable& table, double fps, const std::vector<int>& steps,
                  MetricTable::Average avg, size_t windows) {
  std::vector<std::string> actions = table.actions();
  actions.push_back("average");
  for (const std::string& metric : table.metrics()) {
    std::printf("\n%s\n%-22s", metric_label(metric), "ms");
    for (int s : steps) std::printf(" %8.0f", s * 1000.0 / fps);
    std::printf("\n");
    for (const std::string& action : actions) {
      bool header = false;
      for (const std::string& method : table.methods()) {
        if (std::isnan(table.value(method, action, metric, steps.front(), avg))) continue;
        if (!header) {
          if (action == "average")
            std::printf(
                "average (%s, %zu windows)\n",
                avg == MetricTable::Average::kOverActions ? "mean of actions" : "pooled windows",
                windows);
          else
            std::printf("%s\n", action.c_str());
          header = true;
        }
        std::printf("  %-20s", method.c_str());
        for (int s : steps) std::printf(" %8.3f", table.value(method, action, metric, s, avg));
        std::printf("\n");
      }
    }
  }
}

void run_evaluate(const EvaluateArgs& a) {
  if (a.checkpoint.empty() && !a.baselines_only)
    throw Error("evaluate: --checkpoint is required (or --baselines-only)");
  if (a.samples < 0 || a.samples == 1) throw Error("--samples must be 0 or at least 2");
  if (!(a.occlusion >= 0 && a.occlusion <= 1)) throw Error("--occlusion must be in [0, 1]");
  if (int(a.occlusion > 0) + int(!a.occlude_joints.empty()) + int(a.stored_masks) > 1)
    throw Error("evaluate: give one of --occlusion, --occlude-joints and --stored-masks");
  // The convention only matters for occluded joints of a Motron model.
  const bool occluded_input_used =
      (a.occlusion > 0 || !a.occlude_joints.empty() || a.stored_masks) && !a.baselines_only &&
      !a.checkpoint.empty();
  if (a.occluded_input != "identity" && !occluded_input_used)
    std::fprintf(stderr,
                 "evaluate: --occluded-input has no effect without --occlusion and a "
                 "Motron checkpoint\n");
  // The model's rate, history and horizon come from the checkpoint; without one, from options.
  std::unique_ptr<Checkpoint> ckpt;
  double fps = a.fps;
  int history = a.history, max_horizon = 0;
  if (!a.checkpoint.empty()) {
    ckpt = std::make_unique<Checkpoint>(load_checkpoint(a.checkpoint));
    fps = ckpt->model.fps;
    history = ckpt->model.history;
    max_horizon = ckpt->model.horizon;
  }
  if (!(fps > 0)) throw Error("--fps must be positive");
  if (history < 2) throw Error("--history must be at least 2");
  const double horizon_ms =
      a.horizon_ms > 0 ? a.horizon_ms : (max_horizon > 0 ? max_horizon * 1000.0 / fps : 1000.0);
  const int horizon = int(std::lround(horizon_ms * fps / 1000.0));
  if (horizon < 1) throw Error("--horizon-ms is shorter than one frame");
  if (max_horizon > 0 && horizon > max_horizon && !a.baselines_only)
    throw Error("--horizon-ms " + std::to_string(horizon_ms) + " is longer than the model's " +
                std::to_string(max_horizon) + " steps");

  std::fprintf(stderr, "evaluate: loading %s (%s) at %g Hz, history %d, horizon %d steps\n",
               a.data.c_str(), a.protocol.c_str(), fps, history, horizon);
  const EvalData data = load_eval_data(a.data, a.protocol, fps, history, horizon);
  for (const std::string& m : data.missing)
    std::fprintf(stderr,
                 "evaluate: %s: no file (its draws come from the other subaction, or the "
                 "action is skipped)\n",
                 m.c_str());
  if (ckpt)
    for (size_t c = 0; c < data.clips.size(); ++c)
      require_skeleton(*ckpt, data.clips[c]->skeleton, data.clip_paths[c]);

  ZeroVelocityForecaster zero_velocity;
  ConstantVelocityForecaster constant_velocity;
  std::vector<const PoseForecaster*> forecasters = {&zero_velocity, &constant_velocity};
  std::unique_ptr<MotronPoseForecaster> motron;
  if (ckpt && !a.baselines_only) {
    motron = std::make_unique<MotronPoseForecaster>(model_from_checkpoint(*ckpt, a.checkpoint),
                                                    ckpt->skeleton, history, horizon);
    if (a.sign_rule == "first-frame") motron->set_sign_rule(SignRule::kFirstFrame);
    if (a.occluded_input == "last-seen")
      motron->set_occluded_input(OccludedInput::kHoldLastVisible);
    if (a.no_calibration) motron->set_noise_scales({}, {});
    forecasters.insert(forecasters.begin(), motron.get());
  } else if (a.samples > 0) {
    std::fprintf(stderr, "evaluate: --samples needs a Motron checkpoint; ignored\n");
  }

  EvalOptions opt;
  opt.steps = horizon;
  opt.samples = a.samples;
  opt.seed = a.seed;
  opt.occlusion_rate = a.occlusion;
  opt.occlusion_history = history;  // the model's H (or --history): the stretch training draws
  // Its own stream, so that turning occlusion on does not change the sampled futures' seeds.
  opt.occlusion_seed = window_seed(a.seed, 0x6F63636C75646564ull);
  opt.occluded_joints = a.occlude_joints;
  opt.occluded_frames = a.occluded_frames;
  if (a.stored_masks) {
    opt.stored_masks = data.mask_pointers();
    if (opt.stored_masks.empty())
      throw Error("evaluate: --stored-masks: no clip of " + a.data +
                  " has a stored mask (make the set with motron-sim augment)");
    size_t with = 0;
    double hidden = 0;
    for (const VisibilityMask* m : opt.stored_masks)
      if (m) ++with, hidden += m->occluded_fraction();
    std::fprintf(stderr,
                 "evaluate: history occlusion: the stored masks of %zu of %zu clips (mean "
                 "occluded fraction %.3f, static joints included)\n",
                 with, opt.stored_masks.size(), hidden / double(with));
  }
  if (!a.occlude_joints.empty())
    std::fprintf(stderr, "evaluate: history occlusion: %zu joints over all %d history frames\n",
                 a.occlude_joints.size(), history);
  if (a.occlusion > 0)
    std::fprintf(stderr,
                 "evaluate: history occlusion: each dynamic joint with probability %g over the "
                 "last k ~ U{1..%d} frames (node dropout, spec 12.4)\n",
                 a.occlusion, history);
  // The root position error is the position branch's metric: scored when the model has one
  // (the baselines alongside, on the same windows), and for the baselines alone without a
  // checkpoint. A model without the branch holds the root, which is the hold-still baseline.
  opt.root_position = ckpt ? ckpt->model.position : true;
  MetricTable table;
  const size_t total = data.windows.size();
  const bool tty = isatty(2);
  evaluate_windows(data.clip_pointers(), data.windows, forecasters, opt, &table,
                   [total, tty](size_t done, size_t) {
                     if (tty && (done % 64 == 0 || done == total))
                       std::fprintf(stderr, "\revaluate: %zu / %zu windows", done, total);
                     if (done == total)
                       std::fprintf(stderr, "%sevaluate: %zu windows scored\n", tty ? "\n" : "",
                                    total);
                   });

  const MetricTable::Average avg = data.average_over_actions ? MetricTable::Average::kOverActions
                                                             : MetricTable::Average::kOverWindows;
  print_tables(table, fps, table_steps(fps, horizon), avg, total);

  const std::vector<MetricRow> rows = table.rows(fps, avg);
  std::filesystem::create_directories(a.out);
  const std::vector<std::pair<std::string, std::string>> info = {
      {"protocol", a.protocol},
      {"data", a.data},
      {"checkpoint", a.checkpoint},
      {"fps", fmt_number(fps)},
      {"history", std::to_string(history)},
      {"horizon_steps", std::to_string(horizon)},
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
      {"windows", std::to_string(total)},
      {"average", data.average_over_actions ? "mean of per-action means" : "mean over windows"}};
  write_file_atomically(a.out + "/metrics.csv", metric_rows_to_csv(rows));
  write_file_atomically(a.out + "/metrics.json", metric_rows_to_json(rows, info));
  std::printf("\nwrote %s/metrics.csv and metrics.json (%zu rows)\n", a.out.c_str(), rows.size());
}

}  // namespace

void add_evaluate_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Score Motron and baselines on test windows (MAE-L2, MPJPE, NLL, KDE-NLL, ..., and the root "
      "position error of position models)");
  auto a = std::make_shared<EvaluateArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "Motron checkpoint");
  cmd->add_option("--data", a->data,
                  "Test data folder (H3.6M subject folder such as S5, or a folder of clips)")
      ->required();
  cmd->add_option("--protocol", a->protocol,
                  "h36m-256 | h36m-8 | stride:S | WINDOWS.csv (columns clip,start_frame)")
      ->required();
  cmd->add_option(
      "--samples", a->samples,
      "Sampled futures per window for KDE-NLL, APD, ADE, FDE and the coverage of the 50/90/99 % "
      "sample balls (0 = off; 100 or more for coverage)");
  cmd->add_option("--seed", a->seed, "Sampling seed");
  cmd->add_option("--out", a->out, "Output folder for metrics.csv and metrics.json")->required();
  cmd->add_option("--sign-rule", a->sign_rule,
                  "Hemisphere of the input quaternions: present-frame (decision 12.2) or "
                  "first-frame (the first rule, to measure the revision)")
      ->check(CLI::IsMember({"present-frame", "first-frame"}));
  cmd->add_option("--occlusion", a->occlusion,
                  "Occlude the history as node dropout does in training: per window the last k "
                  "~ U{1..H} frames, each dynamic joint with this probability (Motron sees the "
                  "identity, its decoder starting where the checkpoint's model.occluded_start "
                  "says, or the last value seen with --occluded-input last-seen; the "
                  "baselines the last value seen; --seed seeds the draws)")
      ->capture_default_str();
  cmd->add_option(
         "--occlude-joints", a->occlude_joints,
         "Occlude these joints (skeleton names, comma-separated) over the whole history of "
         "every window, as the paper's occluded-leg figure does; scored like --occlusion "
         "(the *_occluded rows are these joints)")
      ->delimiter(',');
  cmd->add_option("--occluded-frames", a->occluded_frames,
                  "With --occlude-joints: occlude them in the last N history frames only; 0 scores "
                  "them as the occluded group without occluding them (the clean reference); -1 = "
                  "the whole history")
      ->check(CLI::Range(-1, 100000))
      ->capture_default_str();
  cmd->add_option("--occluded-input", a->occluded_input,
                  "How Motron takes an occluded joint under --occlusion or --occlude-joints: "
                  "identity (as node dropout "
                  "trains it; the decoder starts at the identity or, for a checkpoint with "
                  "model.occluded_start: last-visible, at the last visible value) or last-seen "
                  "(the value before the stretch fed to the encoder too, as the baselines)")
      ->check(CLI::IsMember({"identity", "last-seen"}))
      ->capture_default_str();
  cmd->add_flag("--stored-masks", a->stored_masks,
                "Occlude each window's history with the data's stored visibility masks (an "
                "augmented set of motron-sim augment, e.g. line-of-sight sensors); scored like "
                "--occlusion, the *_occluded rows being the joints hidden at the present frame");
  cmd->add_flag("--no-calibration", a->no_calibration,
                "Sample without the checkpoint's calibration factors (motron-sim calibrate), to "
                "score the model before calibration");
  cmd->add_flag("--baselines-only", a->baselines_only,
                "Score only the zero- and constant-velocity baselines (no checkpoint needed)");
  cmd->add_option("--fps", a->fps, "Model frame rate without a checkpoint (Hz)")
      ->capture_default_str();
  cmd->add_option("--history", a->history, "History frames H without a checkpoint")
      ->capture_default_str();
  cmd->add_option("--horizon-ms", a->horizon_ms,
                  "Prediction horizon in ms (default: the model's, or 1000 without a checkpoint)");
  cmd->callback([a] { run_evaluate(*a); });
}

}  // namespace motron::cli
