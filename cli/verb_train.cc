// motron-sim train CONFIG.yaml [--resume CKPT | --init-from CKPT] [--iterations N] [--out DIR]
//                 [--threads N] [--warmup N] [--seed S]: the options of sim::run_training
// (motron/sim/training_run.h) and the Ctrl-C/SIGTERM handlers that stop it cleanly.
#include <atomic>
#include <csignal>
#include <iostream>

#include "motron/sim/training_run.h"
#include "verbs.h"

namespace motron::cli {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int sig) {
  g_stop.store(true);
  // A second Ctrl-C ends the program at once.
  std::signal(sig, SIG_DFL);
}

// The training run with progress on standard output, stopped cleanly by Ctrl-C/SIGTERM.
void train_until_done_or_signalled(sim::TrainRunOptions o) {
  g_stop.store(false);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  o.log = &std::cout;
  o.stop = &g_stop;
  const sim::TrainRunResult r = sim::run_training(o);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::cout << (r.stopped ? "interrupted" : "done") << " at iteration " << r.end_iteration
            << "; last checkpoint " << r.last_checkpoint << "\n";
}

}  // namespace

void add_train_verb(CLI::App& app) {
  auto opt = std::make_shared<sim::TrainRunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train a Motron model from a YAML configuration (sections model: and train:). Writes "
      "OUT/ckpt_NNNNNN.bin every train.checkpoint_every iterations, OUT/ckpt_last.bin and "
      "OUT/ckpt_best.bin (lowest validation loss). Ctrl-C/SIGTERM finishes the current "
      "iteration, writes a checkpoint and exits; --resume continues bit-identically (same "
      "thread count).");
  cmd->add_option("config", opt->config_path, "Configuration file (configs/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--resume", opt->resume, "Training checkpoint to continue from (bit-identical)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--init-from", opt->init_from,
                  "Start from a model's weights (an export or a training checkpoint) with a fresh "
                  "optimiser, continuing its iteration count and schedule, with a learning-rate "
                  "warm-up (--warmup)")
      ->check(CLI::ExistingFile)
      ->excludes("--resume");
  cmd->add_option("--init-iteration", opt->init_iteration,
                  "With --init-from: the iteration to continue from (default: the checkpoint's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--warmup", opt->warmup,
                  "Linear learning-rate warm-up over N optimiser steps (default train.lr_warmup; "
                  "250 with --init-from when that is 0)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--iterations", opt->iterations,
                  "Stop after this iteration (total, counting resumed ones); default "
                  "train.iterations")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out_dir, "Output folder (default train.out_dir)");
  cmd->add_option("--threads", opt->threads, "Worker threads (default train.threads)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--seed", opt->seed,
                  "Training seed (default train.seed): repeated runs of one configuration")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([opt] { train_until_done_or_signalled(*opt); });
}

}  // namespace motron::cli
