#include "io/h5_isolate.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "io/h5.h"

#if TOFU_FUZZ_BUILD
// Under a sanitizer with libFuzzer, a report in the child would run
// libFuzzer's death callback, which saves the input as the fuzzer's own
// crash: the child clears it.
extern "C" void __sanitizer_set_death_callback(void (*)(void)) __attribute__((weak));

// With -fsanitize-coverage=inline-8bit-counters the linker bounds this
// library's coverage counters with these. The child's counts are handed back
// to the parent (CoverageShare), so libFuzzer still sees which checks of the
// reader a rejected input hit.
extern "C" unsigned char __start___sancov_cntrs[] __attribute__((weak, visibility("hidden")));
extern "C" unsigned char __stop___sancov_cntrs[] __attribute__((weak, visibility("hidden")));
#endif

namespace tofu::h5 {

namespace {

#if TOFU_FUZZ_BUILD
// Shared memory for the child's coverage counters.
struct CoverageShare {
  unsigned char* shared = nullptr;
  size_t size = 0;
  CoverageShare() {
    const uintptr_t start = reinterpret_cast<uintptr_t>(__start___sancov_cntrs);
    const uintptr_t stop = reinterpret_cast<uintptr_t>(__stop___sancov_cntrs);
    if (start == 0 || stop <= start) return;
    size = size_t(stop - start);
    void* m = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    shared = m == MAP_FAILED ? nullptr : static_cast<unsigned char*>(m);
    if (shared) std::memset(shared, 0, size);
  }
  ~CoverageShare() {
    if (shared) munmap(shared, size);
  }
  CoverageShare(const CoverageShare&) = delete;
  CoverageShare& operator=(const CoverageShare&) = delete;
  void save() const {  // child
    if (shared) std::memcpy(shared, __start___sancov_cntrs, size);
  }
  void merge() const {  // parent: the child started from the parent's counts
    if (!shared) return;
    for (size_t i = 0; i < size; ++i)
      if (shared[i] > __start___sancov_cntrs[i]) __start___sancov_cntrs[i] = shared[i];
  }
};

// In the child: a sanitizer report ends it with exit status 1, nothing more.
// (Left set, libFuzzer's callback wrote each input the child died on as a
// crash- artifact of the fuzzer, though the host lived on.)
void clear_death_callback() {
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
}
#else
struct CoverageShare {  // no coverage counters outside the fuzz build
  void save() const {}
  void merge() const {}
};
void clear_death_callback() {}
#endif

constexpr uint32_t kMagic = 0x75666f74;  // "tofu": the child's report is complete

struct Report {
  uint32_t magic;
  int32_t status;
  uint32_t length;
  uint64_t value;  // what the read returned
  char message[1008];
};

bool isolation_disabled() {
  const char* v = std::getenv("TOFU_HDF5_NO_ISOLATION");
  return v && *v && std::strcmp(v, "0") != 0;
}

// The child's limits: enough for any real libtofu file of this size, far
// below what a damaged size field asks for.
uint64_t memory_budget(uint64_t image_bytes) { return (uint64_t(1) << 30) + 8 * image_bytes; }
unsigned cpu_seconds(uint64_t image_bytes) { return 10 + unsigned(image_bytes >> 20); }
unsigned wall_seconds(uint64_t image_bytes) { return 15 + 2 * unsigned(image_bytes >> 20); }

// The address space mapped now (VmSize): the cap is this plus the budget,
// so it works under ASan (terabytes of reserved shadow) and in large hosts.
uint64_t mapped_bytes() {
  FILE* f = std::fopen("/proc/self/statm", "r");
  unsigned long long pages = 0;
  if (f) {
    if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  return pages * uint64_t(sysconf(_SC_PAGESIZE));
}

[[noreturn]] void child(int fd, uint64_t image_bytes, const std::function<uint64_t(std::string*)>& read,
                        const CoverageShare& cov) {
  clear_death_callback();
  // A crash must end this process, whatever handlers the host installed.
  for (int s : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGTRAP, SIGSYS, SIGXCPU, SIGALRM}) signal(s, SIG_DFL);
  sigset_t unblock;
  sigemptyset(&unblock);
  for (int s : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGXCPU, SIGALRM}) sigaddset(&unblock, s);
  sigprocmask(SIG_UNBLOCK, &unblock, nullptr);
  // Silent: libhdf5's and a sanitizer's reports are not the host's output.
  const int null = open("/dev/null", O_WRONLY);
  if (null >= 0) dup2(null, 1), dup2(null, 2);
  const uint64_t mapped = mapped_bytes();
  if (mapped > 0) {
    const rlimit as{rlim_t(mapped + memory_budget(image_bytes)), rlim_t(mapped + memory_budget(image_bytes))};
    setrlimit(RLIMIT_AS, &as);
  }
  const rlim_t cpu = cpu_seconds(image_bytes);
  const rlimit cpul{cpu, cpu + 1};
  setrlimit(RLIMIT_CPU, &cpul);
  // A child stuck without using the CPU (a lock held by another thread of
  // the host at the fork): killed before a fuzzer's 25 s timeout.
  alarm(wall_seconds(image_bytes));

  Report r{};
  r.magic = kMagic;
  std::string message;
  try {
#if TOFU_TEST_HOOKS
    // tests/scene/test_hdf5_isolation.cpp: a child that crashes, or asks for
    // more memory than its cap, on purpose.
    if (const char* fault = std::getenv("TOFU_HDF5_CHECK_FAULT")) {
      if (std::strcmp(fault, "signal") == 0) ::raise(SIGSEGV);
      if (std::strcmp(fault, "alloc") == 0) {
        volatile char* big = new char[size_t(4) << 30];
        big[0] = 1;
      }
    }
#endif
    r.value = read(&message);  // on success the message carries the read's note
    r.status = TOFU_OK;
  } catch (const Error& e) {
    r.status = e.status;
    message = e.message;
  } catch (const std::bad_alloc&) {
    r.status = TOFU_E_IO;
    message = "reading it needs more memory than a libtofu file of its size can (damaged?)";
  } catch (const std::exception& e) {
    r.status = TOFU_E_IO;
    message = e.what();
  }
  cov.save();
  r.length = uint32_t(std::min(message.size(), sizeof r.message));
  std::memcpy(r.message, message.data(), r.length);
  const char* p = reinterpret_cast<const char*>(&r);
  size_t left = sizeof r;
  while (left > 0) {
    const ssize_t k = write(fd, p, left);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    p += k, left -= size_t(k);
  }
  _exit(0);  // no atexit handlers, no flushing of the host's stdio buffers
}

}  // namespace

void check_in_child(const std::string& path, uint64_t image_bytes, const std::function<void()>& read) {
  std::string note;
  count_in_child(
      path, image_bytes,
      [&](std::string*) {
        read();
        return uint64_t(0);
      },
      &note);
}

uint64_t count_in_child(const std::string& path, uint64_t image_bytes,
                        const std::function<uint64_t(std::string* note)>& read, std::string* note,
                        std::string* died) {
  if (isolation_disabled()) return read(note);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) raise(TOFU_E_IO, path + ": cannot check it in a separate process (pipe: " + std::strerror(errno) + ")");
  const CoverageShare cov;
  const pid_t pid = fork();
  if (pid < 0) {
    const int e = errno;
    close(fds[0]), close(fds[1]);
    raise(TOFU_E_IO, path + ": cannot check it in a separate process (fork: " + std::strerror(e) + ")");
  }
  if (pid == 0) {
    close(fds[0]);
    child(fds[1], image_bytes, read, cov);
  }
  close(fds[1]);
  // The report (a few hundred bytes) fits the pipe: read it to the end.
  Report r{};
  char* p = reinterpret_cast<char*>(&r);
  size_t got = 0;
  while (got < sizeof r) {
    const ssize_t k = ::read(fds[0], p + got, sizeof r - got);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    got += size_t(k);
  }
  close(fds[0]);
  int ws = 0;
  pid_t w;
  do w = waitpid(pid, &ws, 0);
  while (w < 0 && errno == EINTR);
  cov.merge();
  // A complete report is the answer even if the host reaps children itself
  // (SIGCHLD ignored: waitpid fails with ECHILD).
  if (got == sizeof r && r.magic == kMagic && r.length <= sizeof r.message) {
    if (r.status == TOFU_OK) {
      note->assign(r.message, r.length);
      return r.value;
    }
    raise(tofu_status(r.status), std::string(r.message, r.length));
  }
  std::string why = "it died";
  if (w == pid && WIFSIGNALED(ws)) {
    const int s = WTERMSIG(ws);
    why = s == SIGXCPU   ? "no result within " + std::to_string(cpu_seconds(image_bytes)) + " s of CPU"
          : s == SIGALRM ? "no result within " + std::to_string(wall_seconds(image_bytes)) + " s"
                                       : "signal " + std::to_string(s);
  } else if (w == pid && WIFEXITED(ws)) {
    why = "exit status " + std::to_string(WEXITSTATUS(ws));
  }
  const std::string sentence = path + " is damaged: the HDF5 library failed reading it (" + why + ")";
  if (!died) raise(TOFU_E_IO, sentence);
  *died = sentence;
  return 0;
}

}  // namespace tofu::h5
