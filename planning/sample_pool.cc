// SPDX-License-Identifier: BSD-3-Clause
#include "planning/sample_pool.h"

#include <atomic>
#include <chrono>
#include <utility>

#include "core/errors.h"
#include "core/random.h"

namespace dexplan {

struct SamplePool::Context {
  Context(const Problem& problem, const DmpPlannerOptions& options)
      : checker(problem.hand, problem.object, options.validity),
        projector(problem.hand, problem.object, options.projection),
        sampler(problem, options.sampler_options(), &projector, &checker),
        paths(problem.object),
        local(&checker, &paths, options.local) {}
  ValidityChecker checker;
  GsProjector projector;
  GsNodeSampler sampler;
  SurfacePathFactory paths;
  LocalPlanner local;
};

SamplePool::SamplePool(const Problem& problem, const DmpPlannerOptions& options,
                       std::uint64_t stream_seed, GsNodeSampler* sampler,
                       ValidityChecker* checker, int threads, int lookahead)
    : problem_(problem),
      options_(options),
      stream_seed_(stream_seed),
      sampler_(sampler),
      checker_(checker),
      threads_(threads),
      lookahead_(lookahead) {
  DEXPLAN_DEMAND(threads >= 1 && lookahead >= 1);
}

SamplePool::~SamplePool() {
  abort_.store(true, std::memory_order_relaxed);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void SamplePool::set_goal_fraction(double fraction) { goal_fraction_ = fraction; }

SampleDraw SamplePool::Draw(GsNodeSampler* sampler, ValidityChecker* checker,
                            std::uint64_t k) const {
  RandomGenerator rng(DeriveSeed(stream_seed_, k));
  SampleDraw draw;
  const PlanningCounters before = checker->counters();
  draw.goal = goal_fraction_ > 0.0 && rng.Uniform01() < goal_fraction_;
  draw.configuration = draw.goal ? sampler->SampleGoal(&rng) : sampler->Sample(&rng);
  draw.counters = checker->counters() - before;
  return draw;
}

int SamplePool::FirstFree() const {
  for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
    if (slots_[i].state == SlotState::kFree) return i;
  }
  return -1;
}

void SamplePool::DrawInCaller(int i, std::unique_lock<std::mutex>* lock) {
  slots_[i].state = SlotState::kDrawing;
  const std::uint64_t k = next_ + static_cast<std::uint64_t>(i);
  lock->unlock();
  SampleDraw draw = Draw(sampler_, checker_, k);
  caller_ += draw.counters;
  lock->lock();
  // Only the caller pops slots, so sample k is still at index i.
  slots_[i].draw = std::move(draw);
  slots_[i].state = SlotState::kDone;
}

void SamplePool::StartWorkers() {
  slots_.resize(static_cast<std::size_t>(lookahead_));
  workers_.reserve(static_cast<std::size_t>(threads_ - 1));
  for (int t = 1; t < threads_; ++t) workers_.emplace_back([this] { Work(); });
}

void SamplePool::Work() {
  try {
    // Built here, in parallel with the caller's work: a checker's collision models take a
    // while on large meshes.
    Context context(problem_, options_);
    // The destructor, or the caller's clock, gives up the work in progress.
    const auto aborted = [this] { return abort_.load(std::memory_order_relaxed); };
    context.projector.SetStop(aborted);
    context.sampler.SetStop(aborted);
    context.local.SetStop(aborted);
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      work_.wait(lock, [this] {
        return stopping_ || next_task_ < tasks_.size() || FirstFree() >= 0;
      });
      if (stopping_) return;
      if (next_task_ < tasks_.size()) {
        // A local path the caller waits for comes before samples drawn ahead.
        const std::size_t t = next_task_++;
        const auto [a, b] = tasks_[t];
        lock.unlock();
        LocalPathResult result = context.local.CheckLinearPath(*a, *b);
        lock.lock();
        task_results_[t] = std::move(result);
        ++tasks_done_;
        done_.notify_all();
        continue;
      }
      const int i = FirstFree();
      slots_[i].state = SlotState::kDrawing;
      const std::uint64_t k = next_ + static_cast<std::uint64_t>(i);
      lock.unlock();
      SampleDraw draw = Draw(&context.sampler, &context.checker, k);
      lock.lock();
      if (stopping_) return;
      // The caller pops slots only once they are done, so sample k is at k - next_.
      Slot& slot = slots_[static_cast<std::size_t>(k - next_)];
      slot.draw = std::move(draw);
      slot.state = SlotState::kDone;
      done_.notify_all();
    }
  } catch (...) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
    done_.notify_all();
  }
}

SampleDraw SamplePool::Next(const std::function<bool()>& stop) {
  if (threads_ == 1) {
    SampleDraw draw = Draw(sampler_, checker_, next_++);
    caller_ += draw.counters;
    consumed_ += draw.counters;
    return draw;
  }
  if (workers_.empty()) StartWorkers();
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    if (error_) std::rethrow_exception(error_);
    Slot& front = slots_.front();
    if (front.state == SlotState::kDone) {
      SampleDraw draw = std::move(front.draw);
      slots_.pop_front();
      slots_.emplace_back();
      ++next_;
      lock.unlock();
      work_.notify_one();
      consumed_ += draw.counters;
      return draw;
    }
    if (front.state == SlotState::kFree) {
      DrawInCaller(0, &lock);
      continue;
    }
    // A worker is drawing the next sample: draw a later one meanwhile, or wait.
    if (const int i = FirstFree(); i >= 0) {
      DrawInCaller(i, &lock);
      continue;
    }
    if (stop()) {
      abort_.store(true, std::memory_order_relaxed);
      return {};
    }
    done_.wait_for(lock, std::chrono::milliseconds(5));
  }
}

std::vector<LocalPathResult> SamplePool::CheckLinearPaths(
    LocalPlanner* local,
    const std::vector<std::pair<const ManipulationConfiguration*,
                                const ManipulationConfiguration*>>& pairs,
    const std::function<bool()>& stop) {
  auto check_in_caller = [&](const std::pair<const ManipulationConfiguration*,
                                             const ManipulationConfiguration*>& pair) {
    LocalPathResult result = local->CheckLinearPath(*pair.first, *pair.second);
    caller_ += result.spent;
    return result;
  };
  if (threads_ == 1 || pairs.size() < 2) {
    std::vector<LocalPathResult> results;
    results.reserve(pairs.size());
    for (const auto& pair : pairs) results.push_back(check_in_caller(pair));
    return results;
  }
  if (workers_.empty()) StartWorkers();
  std::unique_lock<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
  tasks_ = pairs;
  task_results_.assign(pairs.size(), LocalPathResult{});
  next_task_ = 0;
  tasks_done_ = 0;
  lock.unlock();
  work_.notify_all();
  lock.lock();
  while (tasks_done_ < tasks_.size()) {
    if (error_) std::rethrow_exception(error_);
    if (next_task_ < tasks_.size()) {
      const std::size_t t = next_task_++;
      lock.unlock();
      LocalPathResult result = check_in_caller(tasks_[t]);
      lock.lock();
      task_results_[t] = std::move(result);
      ++tasks_done_;
      continue;
    }
    if (stop()) abort_.store(true, std::memory_order_relaxed);
    done_.wait_for(lock, std::chrono::milliseconds(5));
  }
  std::vector<LocalPathResult> results = std::move(task_results_);
  tasks_.clear();
  task_results_.clear();
  next_task_ = 0;
  tasks_done_ = 0;
  return results;
}

}  // namespace dexplan
