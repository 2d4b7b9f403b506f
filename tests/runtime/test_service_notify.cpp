// ServiceNotifier (firmware/runtime): the datagrams systemd would receive, byte for byte, on a
// path socket and an abstract one; the watchdog period from WATCHDOG_USEC / WATCHDOG_PID; a
// disabled notifier without NOTIFY_SOCKET; and that a full or missing receiver fails a call
// instead of blocking it. This test plays the service manager with its own datagram socket.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

#include "dfcov/runtime/service_notify.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::runtime::ServiceNotifier;

void clear_environment() {
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  unsetenv("WATCHDOG_PID");
}

// The manager's side: a bound datagram socket, removed (with its folder) at the end.
struct Receiver {
  int fd = -1;
  std::string folder;
  std::string path;

  ~Receiver() {
    if (fd >= 0) close(fd);
    if (!path.empty()) unlink(path.c_str());
    if (!folder.empty()) rmdir(folder.c_str());
  }

  // The next datagram already queued, or "<none>"; never waits (a sent datagram on AF_UNIX is
  // in the queue when sendto returns).
  std::string take() const {
    char buffer[512];
    const ssize_t n = recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
    return n < 0 ? std::string("<none>") : std::string(buffer, static_cast<std::size_t>(n));
  }
};

// A socket at <tmp>/dfcov-notify-XXXXXX/notify; NOTIFY_SOCKET names it.
bool bind_path(Receiver& r) {
  char folder[] = "/tmp/dfcov-notify-XXXXXX";
  if (mkdtemp(folder) == nullptr) return false;
  r.folder = folder;
  r.path = r.folder + "/notify";
  r.fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, r.path.c_str(), r.path.size() + 1);
  if (r.fd < 0 || bind(r.fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) return false;
  return setenv("NOTIFY_SOCKET", r.path.c_str(), 1) == 0;
}

// A socket in the abstract namespace; NOTIFY_SOCKET = "@<name>".
bool bind_abstract(Receiver& r) {
  const std::string name = "dfcov-notify-test-" + std::to_string(getpid());
  r.fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path + 1, name.data(), name.size());  // sun_path[0] = '\0': abstract
  const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  if (r.fd < 0 || bind(r.fd, reinterpret_cast<const sockaddr*>(&a), length) != 0) return false;
  return setenv("NOTIFY_SOCKET", ("@" + name).c_str(), 1) == 0;
}

void expect_the_three_messages(ServiceNotifier& n, const Receiver& r) {
  assert_true(n.enabled());
  assert_true(n.ready());
  assert_string_equal(r.take().c_str(), "READY=1");
  assert_true(n.watchdog());
  assert_string_equal(r.take().c_str(), "WATCHDOG=1");
  assert_true(n.stopping());
  assert_string_equal(r.take().c_str(), "STOPPING=1");
  assert_true(n.status("tick 20 Hz, 3 neighbours"));
  assert_string_equal(r.take().c_str(), "STATUS=tick 20 Hz, 3 neighbours");
  assert_string_equal(r.take().c_str(), "<none>");  // one datagram per call, nothing more
}

void a_path_socket_gets_every_message_byte_exact(void** /*state*/) {
  clear_environment();
  Receiver r;
  assert_true(bind_path(r));
  ServiceNotifier n = ServiceNotifier::from_environment();
  expect_the_three_messages(n, r);
  clear_environment();
}

void an_abstract_socket_gets_every_message_byte_exact(void** /*state*/) {
  clear_environment();
  Receiver r;
  assert_true(bind_abstract(r));
  ServiceNotifier n = ServiceNotifier::from_environment();
  expect_the_three_messages(n, r);
  clear_environment();
}

void the_watchdog_period_comes_from_watchdog_usec_and_pid(void** /*state*/) {
  clear_environment();
  assert_int_equal(ServiceNotifier::from_environment().watchdog_period_ns(), 0);  // unset
  setenv("WATCHDOG_USEC", "2000000", 1);
  assert_true(ServiceNotifier::from_environment().watchdog_period_ns() == 2000000000LL);
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);  // ours
  assert_true(ServiceNotifier::from_environment().watchdog_period_ns() == 2000000000LL);
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);  // another process's
  assert_int_equal(ServiceNotifier::from_environment().watchdog_period_ns(), 0);
  unsetenv("WATCHDOG_PID");
  for (const char* bad : {"0", "-5", "2s", "", "abc", "99999999999999999999"}) {
    setenv("WATCHDOG_USEC", bad, 1);
    assert_int_equal(ServiceNotifier::from_environment().watchdog_period_ns(), 0);
  }
  clear_environment();
}

void without_notify_socket_every_call_is_a_harmless_no_op(void** /*state*/) {
  clear_environment();
  ServiceNotifier n = ServiceNotifier::from_environment();
  assert_false(n.enabled());
  assert_false(n.ready());
  assert_false(n.watchdog());
  assert_false(n.stopping());
  assert_false(n.status("x"));
  ServiceNotifier by_default;
  assert_false(by_default.enabled());
  assert_false(by_default.watchdog());
  for (const char* bad : {"", "@", "relative/path", "vsock:2:1234"}) {
    setenv("NOTIFY_SOCKET", bad, 1);
    assert_false(ServiceNotifier::from_environment().enabled());
  }
  clear_environment();
}

// MSG_DONTWAIT: a manager that does not read fills its queue, and then a ping fails at once.
void a_full_receiver_fails_the_call_instead_of_blocking(void** /*state*/) {
  clear_environment();
  Receiver r;
  assert_true(bind_path(r));
  ServiceNotifier n = ServiceNotifier::from_environment();
  int sent = 0;
  while (sent < 100000 && n.watchdog()) ++sent;
  assert_true(sent > 0);
  assert_true(sent < 100000);      // the queue filled and the call came back
  assert_false(n.watchdog());      // still full: still refused, still not blocked
  assert_string_equal(r.take().c_str(), "WATCHDOG=1");
  assert_true(n.watchdog());       // room again
  clear_environment();
}

void a_receiver_that_is_gone_fails_the_call(void** /*state*/) {
  clear_environment();
  ServiceNotifier n;
  {
    Receiver r;
    assert_true(bind_path(r));
    n = ServiceNotifier::from_environment();
  }  // socket closed and unlinked
  assert_true(n.enabled());
  assert_false(n.ready());
  assert_false(n.watchdog());
  clear_environment();
}

void status_refuses_what_does_not_fit_one_line(void** /*state*/) {
  clear_environment();
  Receiver r;
  assert_true(bind_path(r));
  ServiceNotifier n = ServiceNotifier::from_environment();
  const std::string longest(ServiceNotifier::kMaxStatus_bytes, 'a');
  assert_true(n.status(longest.c_str()));
  assert_string_equal(r.take().c_str(), ("STATUS=" + longest).c_str());
  assert_false(n.status((longest + "a").c_str()));
  assert_false(n.status("two\nlines"));
  assert_false(n.status(nullptr));
  assert_string_equal(r.take().c_str(), "<none>");
  clear_environment();
}

void moving_hands_the_socket_over(void** /*state*/) {
  clear_environment();
  Receiver r;
  assert_true(bind_path(r));
  setenv("WATCHDOG_USEC", "500000", 1);
  ServiceNotifier first = ServiceNotifier::from_environment();
  ServiceNotifier second(std::move(first));
  assert_false(first.enabled());  // NOLINT(bugprone-use-after-move): the moved-from state is the point
  assert_false(first.ready());
  assert_true(second.ready());
  assert_string_equal(r.take().c_str(), "READY=1");
  assert_true(second.watchdog_period_ns() == 500000000LL);
  ServiceNotifier third;
  third = std::move(second);
  assert_true(third.watchdog());
  assert_string_equal(r.take().c_str(), "WATCHDOG=1");
  clear_environment();
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_path_socket_gets_every_message_byte_exact),
      cmocka_unit_test(an_abstract_socket_gets_every_message_byte_exact),
      cmocka_unit_test(the_watchdog_period_comes_from_watchdog_usec_and_pid),
      cmocka_unit_test(without_notify_socket_every_call_is_a_harmless_no_op),
      cmocka_unit_test(a_full_receiver_fails_the_call_instead_of_blocking),
      cmocka_unit_test(a_receiver_that_is_gone_fails_the_call),
      cmocka_unit_test(status_refuses_what_does_not_fit_one_line),
      cmocka_unit_test(moving_hands_the_socket_over),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
