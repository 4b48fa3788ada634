// mpbench worker: the job queue's task worker process (started by `mpbench serve`).
#include "cli/command.hpp"
#include "cli/limit_flags.hpp"
#include "cli/planners_option.hpp"
#include "mpbench/server/task_worker.hpp"

MPB_COMMAND(worker,
            "(internal) task worker process of `mpbench serve`: --db FILE [--max-* limits]") {
  mpb::cli::load_planners_option(args);
  mpb::server::TaskWorkerOptions options;
  options.db_path = args.required("db");
  const long long memory_mb = args.integer("memory-mb", 0);
  const long long nice = args.integer("nice", 10);
  options.limits = mpb::cli::admission_limit_flags(args, options.limits);  // serve's, as flags
  args.finish();
  if (memory_mb < 0 || memory_mb > (1 << 24))
    throw mpb::cli::UsageError("--memory-mb out of range");
  if (nice < 0 || nice > 19) throw mpb::cli::UsageError("--nice must be in [0, 19]");
  options.memory_mb = static_cast<size_t>(memory_mb);
  options.nice = static_cast<int>(nice);
  return mpb::server::run_task_worker(options);
}
