// The host's floor under the pipeline's latency: what one hand-over between two threads costs when
// the receiving thread sleeps, as every hop of the DDS pipeline does (publisher -> the aligner's
// reader thread -> its worker -> the state's writer -> the reader). No DDS here: two threads (or
// two processes sharing one page) pass a time stamp back and forth, and the receiver records
// CLOCK_MONOTONIC at its wake-up minus the sender's stamp (one clock on one host). Waits:
//   futex  the receiver sleeps in FUTEX_WAIT, the sender FUTEX_WAKEs it (what a condition
//          variable, a semaphore or Fast DDS's shared-memory port notification come down to)
//   pipe   the receiver blocks in read(2) on a pipe, the sender write(2)s one byte
//   spin   the receiver polls the shared word (no sleep: the cache-line transfer alone)
// With --period-us P the sender waits P µs before each hand-over (200 Hz: 5000), so the receiver
// has gone idle as it does between IMU samples; 0 is back to back.
//
//   wakeup_floor [--mode thread|process] [--wait futex|pipe|spin] [--samples N] [--period-us P]
//
// Prints one line: mode, wait, samples, one-way p50 / p90 / p99 / max [µs]. docs/performance.md.
#include <linux/futex.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

namespace {

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t) {
  timespec ts{static_cast<time_t>(t / 1000000000), static_cast<long>(t % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

enum class Wait { kFutex, kPipe, kSpin };

/// One direction of the ping-pong: a sequence word the receiver waits on and the sender's stamp.
struct alignas(64) Channel {
  std::atomic<std::uint32_t> seq{0};
  std::atomic<std::int64_t> sent_ns{0};
};

struct Shared {
  Channel ch[2];                        // 0: a -> b, 1: b -> a
  std::int64_t latency_ns[2][1 << 20];  // per direction, per sample
};

constexpr std::size_t kMaxSamples = 1 << 20;

int futex(std::atomic<std::uint32_t>* addr, int op, std::uint32_t val) {
  // a shared (not FUTEX_PRIVATE) futex: valid across processes on a MAP_SHARED page
  return static_cast<int>(syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(addr), op, val, nullptr, nullptr, 0));
}

struct Side {
  Shared* sh;
  Wait wait;
  int pipe_in = -1, pipe_out = -1;  // read from / write to (kPipe)
  int me = 0;                       // 0: a (starts), 1: b

  void send(std::uint32_t seq) {
    Channel& c = sh->ch[me];
    c.sent_ns.store(now_ns(), std::memory_order_relaxed);
    c.seq.store(seq, std::memory_order_release);
    if (wait == Wait::kFutex) {
      futex(&c.seq, FUTEX_WAKE, 1);
    } else if (wait == Wait::kPipe) {
      const char b = 1;
      if (write(pipe_out, &b, 1) != 1) std::perror("write");
    }
  }
  /// Waits for `seq` from the other side; returns the one-way latency.
  std::int64_t receive(std::uint32_t seq) {
    Channel& c = sh->ch[1 - me];
    if (wait == Wait::kPipe) {
      char b = 0;
      if (read(pipe_in, &b, 1) != 1) std::perror("read");
    }
    for (;;) {
      const std::uint32_t s = c.seq.load(std::memory_order_acquire);
      if (s == seq) break;
      if (wait == Wait::kFutex) futex(&c.seq, FUTEX_WAIT, s);
    }
    return now_ns() - c.sent_ns.load(std::memory_order_relaxed);
  }
};

void run_a(Side a, std::size_t n, std::int64_t period_ns) {
  std::int64_t next = now_ns();
  for (std::size_t i = 0; i < n; ++i) {
    if (period_ns > 0) {
      next += period_ns;
      sleep_until_ns(next);
    }
    a.send(static_cast<std::uint32_t>(2 * i + 1));
    a.sh->latency_ns[1][i] = a.receive(static_cast<std::uint32_t>(2 * i + 2));
  }
}

void run_b(Side b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    b.sh->latency_ns[0][i] = b.receive(static_cast<std::uint32_t>(2 * i + 1));
    b.send(static_cast<std::uint32_t>(2 * i + 2));
  }
}

double pct(std::vector<std::int64_t>& v, double p) {
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return static_cast<double>(v[k]) / 1000.0;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "wakeup_floor: %s\nusage: wakeup_floor [--mode thread|process] [--wait futex|pipe|spin] "
               "[--samples N (1..%zu)] [--period-us P]\n",
               why, kMaxSamples);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode = "process", wait_s = "futex";
  std::size_t n = 20000;
  long period_us = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage(("missing value for " + k).c_str());
    const std::string v = argv[++i];
    if (k == "--mode") {
      mode = v;
    } else if (k == "--wait") {
      wait_s = v;
    } else if (k == "--samples") {
      n = std::strtoul(v.c_str(), nullptr, 10);
    } else if (k == "--period-us") {
      period_us = std::strtol(v.c_str(), nullptr, 10);
    } else {
      usage(("unknown option " + k).c_str());
    }
  }
  if (mode != "thread" && mode != "process") usage(("--mode " + mode + ": thread or process").c_str());
  const Wait wait = wait_s == "futex" ? Wait::kFutex : wait_s == "pipe" ? Wait::kPipe : Wait::kSpin;
  if (wait_s != "futex" && wait_s != "pipe" && wait_s != "spin") usage(("--wait " + wait_s).c_str());
  if (n < 1 || n > kMaxSamples) usage("--samples out of range");
  if (period_us < 0 || period_us > 1000000) usage("--period-us: 0..1000000");

  void* mem = mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mem == MAP_FAILED) {
    std::perror("mmap");
    return 1;
  }
  Shared* sh = new (mem) Shared;
  int ab[2] = {-1, -1}, ba[2] = {-1, -1};
  if (wait == Wait::kPipe && (pipe(ab) != 0 || pipe(ba) != 0)) {
    std::perror("pipe");
    return 1;
  }
  const Side a{sh, wait, ba[0], ab[1], 0};
  const Side b{sh, wait, ab[0], ba[1], 1};
  const std::int64_t period_ns = period_us * 1000;
  if (mode == "thread") {
    std::thread tb(run_b, b, n);
    run_a(a, n, period_ns);
    tb.join();
  } else {
    const pid_t pid = fork();
    if (pid < 0) {
      std::perror("fork");
      return 1;
    }
    if (pid == 0) {
      run_b(b, n);
      _exit(0);
    }
    run_a(a, n, period_ns);
    int status = 0;
    waitpid(pid, &status, 0);
  }
  std::vector<std::int64_t> v;
  v.reserve(2 * n);
  for (int d = 0; d < 2; ++d) v.insert(v.end(), sh->latency_ns[d], sh->latency_ns[d] + n);
  std::printf("%s %s samples %zu period %ld us one-way [us]: p50 %.1f p90 %.1f p99 %.1f max %.1f\n", mode.c_str(),
              wait_s.c_str(), v.size(), period_us, pct(v, 0.5), pct(v, 0.9), pct(v, 0.99), pct(v, 1.0 - 1e-12));
  return 0;
}
