#include "motron/sim/training_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/model/trainer.h"
#include "motron/sim/training_data.h"

namespace motron::sim {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Optimiser steps of linear warm-up after --init-from when neither the config nor --warmup sets
// one: AMSGrad's first steps divide by second moments estimated from one or two batches, which
// are steps of about the full learning rate in every parameter, enough to undo a trained model.
constexpr long kInitFromWarmup = 250;

namespace {

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[32];
  const long t = std::lround(s);
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else
    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  return b;
}

std::string number(double v, const char* fmt = "%.4f") {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// The configuration with the options' overrides, and the checkpoint to start from (--resume or
// --init-from) in *start. The checkpoint is read first: a resumed run keeps the warm-up it was
// started with.
ConfigFile load_run_config(const TrainRunOptions& o, Checkpoint* start) {
  ConfigFile cfg = load_config_yaml(o.config_path);
  if (o.iterations >= 0) cfg.train.iterations = o.iterations;
  if (!o.out_dir.empty()) cfg.train.out_dir = o.out_dir;
  if (o.threads > 0) cfg.train.threads = o.threads;
  if (o.seed >= 0) cfg.train.seed = static_cast<unsigned long long>(o.seed);
  if (!o.resume.empty() && !o.init_from.empty())
    throw Error(
        "--resume and --init-from exclude each other (resume continues a training state, "
        "init-from starts a new optimiser from a model's weights)");
  const std::string start_path = !o.resume.empty() ? o.resume : o.init_from;
  if (!start_path.empty()) *start = load_checkpoint(start_path);
  if (o.warmup >= 0)
    cfg.train.lr_warmup = o.warmup;
  else if (!o.init_from.empty() && cfg.train.lr_warmup == 0)
    cfg.train.lr_warmup = kInitFromWarmup;
  else if (!o.resume.empty() && start->has_training_state)
    cfg.train.lr_warmup = start->train.lr_warmup;
  if (cfg.train.train_data.empty())
    throw file_error(o.config_path, 0, "train.train_data is empty: nothing to train on");
  return cfg;
}

// The skeleton and the sequences a run trains and validates on; the trainer keeps pointers to
// them, so they live as long as the run.
struct RunData {
  Skeleton skeleton;
  SequenceSet train, val;
  DataReport train_report, val_report;
};

RunData load_run_data(const ConfigFile& cfg, const std::string& config_path) {
  RunData d;
  d.skeleton = config_skeleton(cfg);
  d.train = load_training_sequences(cfg.train.train_data, d.skeleton, cfg.model.fps,
                                    cfg.train.mirror, cfg.train.threads, &d.train_report,
                                    /*exclude=*/cfg.train.val_data, cfg.train.skip_other_skeletons);
  // Skipping is for a few odd clips: if most are skipped, the model's rig is the odd one (with
  // `from-data`, the first clip of train_data decides it), and training it would quietly drop
  // the data the user meant.
  const DataReport& tr = d.train_report;
  if (tr.skipped * 2 > tr.files)
    throw file_error(config_path, 0,
                     "train.skip_other_skeletons left out " + std::to_string(tr.skipped) + " of " +
                         std::to_string(tr.files) + " training clips: the model's rig ('" +
                         d.skeleton.name + "', " + std::to_string(d.skeleton.num_joints()) +
                         " joints) is the minority; name the intended rig with model.skeleton: "
                         "<clip file>");
  if (!cfg.train.val_data.empty())
    d.val = load_training_sequences(cfg.train.val_data, d.skeleton, cfg.model.fps, false,
                                    cfg.train.threads, &d.val_report, {},
                                    cfg.train.skip_other_skeletons);
  return d;
}

void log_run_data(std::ostream& log, const ConfigFile& cfg, const RunData& d,
                  const Trainer& trainer) {
  const DataReport &tr = d.train_report, &vr = d.val_report;
  log << "train: " << tr.files << " files"
      << (tr.excluded ? ", " + std::to_string(tr.excluded) + " held out for validation" : "")
      << (tr.skipped ? ", " + std::to_string(tr.skipped) + " of another hierarchy left out" : "")
      << " -> " << tr.sequences << " sequences, " << tr.frames << " frames, "
      << trainer.num_windows() << " windows of " << cfg.model.history + cfg.model.horizon
      << " frames; val: " << vr.files << " files, " << trainer.num_validation_batches()
      << " batches; " << trainer.model().layout.total << " parameters; " << cfg.train.threads
      << " threads" << std::endl;
}

// Where the trainer starts: a resumed training state, a model's weights (--init-from), or the
// fresh initialisation it was built with.
void start_trainer(Trainer& trainer, const TrainRunOptions& o, const Checkpoint& start,
                   const ConfigFile& cfg) {
  std::ostream* log = o.log;
  if (!o.resume.empty()) {
    trainer.restore(start, o.resume);
    if (log)
      *log << "resumed " << o.resume << " at iteration " << trainer.iteration()
           << (start.has_training_state ? "" : " (weights only: fresh optimiser and data order)")
           << std::endl;
  } else if (!o.init_from.empty()) {
    const long it = o.init_iteration >= 0 ? o.init_iteration : static_cast<long>(start.iteration);
    trainer.init_from(start, o.init_from, it);
    if (log)
      *log << "initialised from " << o.init_from << "'s weights at iteration "
           << trainer.iteration() << (it < 0 ? " (the file does not record its iteration)" : "")
           << "; fresh optimiser, learning-rate warm-up over " << cfg.train.lr_warmup << " steps"
           << std::endl;
  }
}

// The run's checkpoints in its output folder (created here).
class CheckpointFiles {
 public:
  CheckpointFiles(std::string out_dir, const Trainer& trainer)
      : out_dir_(std::move(out_dir)), trainer_(trainer) {
    std::error_code ec;
    fs::create_directories(out_dir_, ec);
    if (ec) throw file_error(out_dir_, 0, "cannot create the output folder");
  }

  // Writes OUT/name (with the training state) and returns its path.
  std::string save(const std::string& name) const {
    const std::string p = (fs::path(out_dir_) / name).string();
    save_checkpoint(p, trainer_.make_checkpoint(true));
    return p;
  }

  // ckpt_NNNNNN.bin of the current iteration and ckpt_last.bin, recorded in *res.
  void write_regular(TrainRunResult* res) const {
    char name[32];
    std::snprintf(name, sizeof name, "ckpt_%06lld.bin",
                  static_cast<long long>(trainer_.iteration()));
    save(name);
    res->last_checkpoint = save("ckpt_last.bin");
  }

 private:
  std::string out_dir_;
  const Trainer& trainer_;
};

// The iterations since the last progress line, for the samples-per-second figure.
struct ProgressWindow {
  Clock::time_point start = Clock::now();
  long iterations = 0;
};

void log_progress(std::ostream& log, const ConfigFile& cfg, const StepResult& r, long it,
                  long target, double last_val, ProgressWindow* w) {
  const double dt = std::chrono::duration<double>(Clock::now() - w->start).count();
  const double rate = dt > 0 ? w->iterations * cfg.train.batch_size / dt : NAN;
  const double left = rate > 0 ? (target - it) * cfg.train.batch_size / rate : NAN;
  char line[256];
  std::snprintf(line, sizeof line,
                "iter %ld/%ld  loss %s  val %s  T' %d  |g| %s  lr %s  %s samples/s  left %s", it,
                target, number(r.loss).c_str(), number(last_val).c_str(), r.horizon,
                number(r.grad_norm, "%.3g").c_str(), number(r.learning_rate, "%.3g").c_str(),
                number(rate, "%.1f").c_str(), duration_text(left).c_str());
  log << line << std::endl;
  w->start = Clock::now();
  w->iterations = 0;
}

// Steps to train.iterations (or until o.stop is set), validating, logging and checkpointing on
// the configured periods.
void train_loop(Trainer& trainer, const ConfigFile& cfg, const TrainRunOptions& o,
                const CheckpointFiles& files, TrainRunResult* res) {
  const long target = cfg.train.iterations;
  double last_val = std::isnan(trainer.best_val_loss()) ? NAN : trainer.best_val_loss();
  ProgressWindow window;
  while (trainer.iteration() < target) {
    const auto t0 = Clock::now();
    const StepResult r = trainer.step();
    trainer.add_elapsed(std::chrono::duration<double>(Clock::now() - t0).count());
    res->losses.push_back(r.loss);
    ++window.iterations;
    const long it = trainer.iteration();
    if (!std::isfinite(r.loss) && o.log)
      *o.log << "warning: non-finite loss at iteration " << it << std::endl;

    if (it % cfg.train.validate_every == 0 && trainer.num_validation_batches() > 0) {
      last_val = trainer.validate();
      res->val_losses.push_back(last_val);
      if (trainer.record_validation(last_val)) files.save("ckpt_best.bin");
    }
    if (o.log && (it % cfg.train.log_every == 0 || it == target))
      log_progress(*o.log, cfg, r, it, target, last_val, &window);
    if (it % cfg.train.checkpoint_every == 0) files.write_regular(res);
    if (o.stop && o.stop->load()) {
      res->stopped = it < target;
      break;
    }
  }
}

// Always leaves a resumable checkpoint of where training ended.
void finish_run(const Trainer& trainer, const ConfigFile& cfg, std::ostream* log,
                const CheckpointFiles& files, TrainRunResult* res) {
  if (res->last_checkpoint.empty() || trainer.iteration() % cfg.train.checkpoint_every != 0) {
    if (res->stopped) {
      files.write_regular(res);
    } else {
      res->last_checkpoint = files.save("ckpt_last.bin");
    }
  }
  if (log && res->stopped)
    *log << "stopped at iteration " << trainer.iteration() << "; checkpoint "
         << res->last_checkpoint << std::endl;
  res->end_iteration = trainer.iteration();
  res->best_val_loss = trainer.best_val_loss();
}

}  // namespace

Skeleton config_skeleton(const ConfigFile& cfg) {
  return resolve_model_skeleton(cfg.model, cfg.train);
}

TrainRunResult run_training(const TrainRunOptions& o) {
  Checkpoint start;
  const ConfigFile cfg = load_run_config(o, &start);
  const RunData data = load_run_data(cfg, o.config_path);
  Trainer trainer(cfg.model, cfg.train, data.skeleton, &data.train, &data.val);
  TrainRunResult res;
  res.num_windows = trainer.num_windows();
  if (o.log) log_run_data(*o.log, cfg, data, trainer);
  start_trainer(trainer, o, start, cfg);
  res.start_iteration = trainer.iteration();
  const CheckpointFiles files(cfg.train.out_dir, trainer);
  train_loop(trainer, cfg, o, files, &res);
  finish_run(trainer, cfg, o.log, files, &res);
  return res;
}

}  // namespace motron::sim
