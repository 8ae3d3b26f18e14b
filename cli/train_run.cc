#include "train_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "motron/error.h"
#include "motron/model/checkpoint.h"
#include "motron/model/trainer.h"
#include "motron/sim/training_data.h"

namespace motron::cli {

namespace fs = std::filesystem;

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

}  // namespace

Skeleton config_skeleton(const ConfigFile& cfg) {
  return sim::resolve_model_skeleton(cfg.model, cfg.train);
}

TrainRunResult run_training(const TrainRunOptions& o) {
  using Clock = std::chrono::steady_clock;
  ConfigFile cfg = load_config_yaml(o.config_path);
  if (o.iterations >= 0) cfg.train.iterations = o.iterations;
  if (!o.out_dir.empty()) cfg.train.out_dir = o.out_dir;
  if (o.threads > 0) cfg.train.threads = o.threads;
  if (o.seed >= 0) cfg.train.seed = static_cast<unsigned long long>(o.seed);
  if (!o.resume.empty() && !o.init_from.empty())
    throw Error(
        "--resume and --init-from exclude each other (resume continues a training state, "
        "init-from starts a new optimiser from a model's weights)");
  // The checkpoint is read first: a resumed run keeps the warm-up it was started with.
  Checkpoint start;
  const std::string start_path = !o.resume.empty() ? o.resume : o.init_from;
  if (!start_path.empty()) start = load_checkpoint(start_path);
  if (o.warmup >= 0)
    cfg.train.lr_warmup = o.warmup;
  else if (!o.init_from.empty() && cfg.train.lr_warmup == 0)
    cfg.train.lr_warmup = kInitFromWarmup;
  else if (!o.resume.empty() && start.has_training_state)
    cfg.train.lr_warmup = start.train.lr_warmup;
  if (cfg.train.train_data.empty())
    throw file_error(o.config_path, 0, "train.train_data is empty: nothing to train on");
  std::ostream* log = o.log;

  const Skeleton skeleton = config_skeleton(cfg);
  sim::DataReport tr, vr;
  const SequenceSet train = sim::load_training_sequences(
      cfg.train.train_data, skeleton, cfg.model.fps, cfg.train.mirror, cfg.train.threads, &tr,
      /*exclude=*/cfg.train.val_data, cfg.train.skip_other_skeletons);
  // Skipping is for a few odd clips: if most are skipped, the model's rig is the odd one (with
  // `from-data`, the first clip of train_data decides it), and training it would quietly drop
  // the data the user meant.
  if (tr.skipped * 2 > tr.files)
    throw file_error(o.config_path, 0,
                     "train.skip_other_skeletons left out " + std::to_string(tr.skipped) + " of " +
                         std::to_string(tr.files) + " training clips: the model's rig ('" +
                         skeleton.name + "', " + std::to_string(skeleton.num_joints()) +
                         " joints) is the minority; name the intended rig with model.skeleton: "
                         "<clip file>");
  SequenceSet val;
  if (!cfg.train.val_data.empty())
    val = sim::load_training_sequences(cfg.train.val_data, skeleton, cfg.model.fps, false,
                                       cfg.train.threads, &vr, {}, cfg.train.skip_other_skeletons);
  Trainer trainer(cfg.model, cfg.train, skeleton, &train, &val);

  TrainRunResult res;
  res.num_windows = trainer.num_windows();
  if (log)
    *log << "train: " << tr.files << " files"
         << (tr.excluded ? ", " + std::to_string(tr.excluded) + " held out for validation" : "")
         << (tr.skipped ? ", " + std::to_string(tr.skipped) + " of another hierarchy left out" : "")
         << " -> " << tr.sequences << " sequences, " << tr.frames << " frames, "
         << trainer.num_windows() << " windows of " << cfg.model.history + cfg.model.horizon
         << " frames; val: " << vr.files << " files, " << trainer.num_validation_batches()
         << " batches; " << trainer.model().layout.total << " parameters; " << cfg.train.threads
         << " threads" << std::endl;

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
  res.start_iteration = trainer.iteration();

  std::error_code ec;
  fs::create_directories(cfg.train.out_dir, ec);
  if (ec) throw file_error(cfg.train.out_dir, 0, "cannot create the output folder");
  auto save = [&](const std::string& name) {
    const std::string p = (fs::path(cfg.train.out_dir) / name).string();
    save_checkpoint(p, trainer.make_checkpoint(true));
    return p;
  };
  auto write_regular = [&]() {
    char name[32];
    std::snprintf(name, sizeof name, "ckpt_%06lld.bin",
                  static_cast<long long>(trainer.iteration()));
    save(name);
    res.last_checkpoint = save("ckpt_last.bin");
  };

  const long target = cfg.train.iterations;
  double last_val = std::isnan(trainer.best_val_loss()) ? NAN : trainer.best_val_loss();
  auto t_window = Clock::now();
  long window_iters = 0;
  double rate = NAN;  // samples per second over the last progress window
  while (trainer.iteration() < target) {
    const auto t0 = Clock::now();
    const StepResult r = trainer.step();
    trainer.add_elapsed(std::chrono::duration<double>(Clock::now() - t0).count());
    res.losses.push_back(r.loss);
    ++window_iters;
    const long it = trainer.iteration();
    if (!std::isfinite(r.loss) && log)
      *log << "warning: non-finite loss at iteration " << it << std::endl;

    if (it % cfg.train.validate_every == 0 && trainer.num_validation_batches() > 0) {
      last_val = trainer.validate();
      res.val_losses.push_back(last_val);
      if (trainer.record_validation(last_val)) save("ckpt_best.bin");
    }
    if (log && (it % cfg.train.log_every == 0 || it == target)) {
      const double dt = std::chrono::duration<double>(Clock::now() - t_window).count();
      rate = dt > 0 ? window_iters * cfg.train.batch_size / dt : NAN;
      const double left = rate > 0 ? (target - it) * cfg.train.batch_size / rate : NAN;
      char line[256];
      std::snprintf(line, sizeof line,
                    "iter %ld/%ld  loss %s  val %s  T' %d  |g| %s  lr %s  %s samples/s  left %s",
                    it, target, number(r.loss).c_str(), number(last_val).c_str(), r.horizon,
                    number(r.grad_norm, "%.3g").c_str(), number(r.learning_rate, "%.3g").c_str(),
                    number(rate, "%.1f").c_str(), duration_text(left).c_str());
      *log << line << std::endl;
      t_window = Clock::now();
      window_iters = 0;
    }
    if (it % cfg.train.checkpoint_every == 0) write_regular();
    if (o.stop && o.stop->load()) {
      res.stopped = it < target;
      break;
    }
  }
  // Always leave a resumable checkpoint of where training ended.
  if (res.last_checkpoint.empty() || trainer.iteration() % cfg.train.checkpoint_every != 0) {
    if (res.stopped) {
      write_regular();
    } else {
      res.last_checkpoint = save("ckpt_last.bin");
    }
  }
  if (log && res.stopped)
    *log << "stopped at iteration " << trainer.iteration() << "; checkpoint " << res.last_checkpoint
         << std::endl;
  res.end_iteration = trainer.iteration();
  res.best_val_loss = trainer.best_val_loss();
  return res;
}

}  // namespace motron::cli
