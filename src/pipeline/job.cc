#include "src/pipeline/job.h"

#include "src/pipeline/terminal.h"

namespace lc::cli {

int Job::defaultThreads() const { return hardwareThreads(); }

std::unique_ptr<runtime::ChunkExchange> singleProcessExchange(runtime::Checkpoint* checkpoint) {
  if (!checkpoint) return nullptr;
  return std::make_unique<runtime::LocalExchange>(checkpoint);
}

std::unique_ptr<runtime::ChunkExchange> Job::makeExchange(runtime::Checkpoint* checkpoint) {
  return singleProcessExchange(checkpoint);
}

namespace {
Job* g_job = nullptr;
}  // namespace

Job& currentJob() {
  static Job single;
  return g_job ? *g_job : single;
}

void setCurrentJob(Job* job) { g_job = job; }

}  // namespace lc::cli
