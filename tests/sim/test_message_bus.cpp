// The in-process radio: who hears a message, when, in what order, and what a loss draw or the
// range drops; and that a queue with a delay, which is never empty, keeps order while it
// reuses its buffers. The estimate-gap metric against a cell-by-cell evaluation.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "runner/estimate_gap.hpp"
#include "runner/message_bus.hpp"
#include "dfcov_test.hpp"

namespace {

using dfcov::Vec2;
using dfcov::sim::CommsSpec;
using dfcov::sim::Message;
using dfcov::sim::MessageBus;

struct Heard {
  std::size_t receiver;
  std::uint16_t source;
  double time_s;
};

Message sample_from(std::uint16_t source, double time_s) {
  Message m;
  m.kind = Message::Kind::sample;
  m.sample.source_id = source;
  m.sample.time_s = time_s;
  return m;
}

std::vector<Heard> deliver(MessageBus& bus, double now_s) {
  std::vector<Heard> heard;
  bus.deliver_due(now_s, [&](std::size_t receiver, const Message& m) {
    heard.push_back({receiver, m.sample.source_id, m.sample.time_s});
  });
  return heard;
}

void every_other_live_agent_hears_once_in_order(void** /*state*/) {
  MessageBus bus(CommsSpec{});
  const std::vector<Vec2> positions = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(3, 0)};
  const std::vector<bool> alive = {true, true, false, true};
  bus.broadcast(sample_from(10, 0.0), 0, 0.0, positions, alive);
  bus.broadcast(sample_from(11, 0.0), 1, 0.0, positions, alive);
  const std::vector<Heard> heard = deliver(bus, 0.0);
  // Neither the sender nor the dead agent 2; sender 0's message before sender 1's.
  assert_int_equal(heard.size(), 4);
  const std::size_t receivers[] = {1, 3, 0, 3};
  const std::uint16_t sources[] = {10, 10, 11, 11};
  for (std::size_t k = 0; k < heard.size(); ++k) {
    assert_int_equal(heard[k].receiver, receivers[k]);
    assert_int_equal(heard[k].source, sources[k]);
  }
  assert_int_equal(bus.sent(), 4);
  assert_true(deliver(bus, 1.0).empty());  // each delivery happens once
}

void a_delay_holds_messages_until_due_and_keeps_order(void** /*state*/) {
  CommsSpec comms;
  comms.delay_s = 19.95;
  MessageBus bus(comms);
  const std::vector<Vec2> positions = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)};
  const std::vector<bool> alive(3, true);
  // 2,000 steps of 0.1 s, both others hearing each: 200 steps' messages are in flight at every
  // delivery, so the queue is never empty, and it moves its pending half to the front of its
  // buffers several times, each time with as much pending as delivered.
  std::int64_t heard_total = 0;
  double last_time_s = -1.0;
  for (int step = 0; step < 2000; ++step) {
    const double t_s = 0.1 * step;
    bus.broadcast(sample_from(1, t_s), 0, t_s, positions, alive);
    for (const Heard& h : deliver(bus, t_s)) {
      // Due 19.95 s after it was sent: at the 200th step after (20 s), not before.
      assert_close(t_s - h.time_s, 20.0, 1e-9, 0.0);
      assert_true(h.time_s >= last_time_s);
      last_time_s = h.time_s;
      ++heard_total;
    }
  }
  // Everything sent up to 20 s before the end, to both receivers.
  assert_int_equal(heard_total, 2 * (2000 - 200));
}

void range_and_loss_drop_deliveries_and_count_them(void** /*state*/) {
  CommsSpec comms;
  comms.range_m = 5.0;
  comms.loss_probability = 0.5;
  comms.seed = 7;
  MessageBus bus(comms);
  const std::vector<Vec2> positions = {Vec2(0, 0), Vec2(4, 0), Vec2(6, 0)};
  const std::vector<bool> alive(3, true);
  std::int64_t heard_total = 0;
  for (int k = 0; k < 1000; ++k) {
    bus.broadcast(sample_from(1, 0.0), 0, 0.0, positions, alive);
    for (const Heard& h : deliver(bus, 0.0)) {
      assert_int_equal(h.receiver, 1);  // agent 2, 6 m away, is out of range
      ++heard_total;
    }
  }
  assert_int_equal(bus.sent(), 2000);
  assert_int_equal(bus.out_of_range(), 1000);
  assert_int_equal(bus.lost() + heard_total, 1000);
  // Half lost, within 4 standard deviations of 1,000 fair draws (±63).
  assert_true(bus.lost() > 437 && bus.lost() < 563);
}

void rounds_are_due_by_round_not_by_time(void** /*state*/) {
  MessageBus bus(CommsSpec{});
  const std::vector<Vec2> positions = {Vec2(0, 0), Vec2(1, 0)};
  const std::vector<bool> alive(2, true);
  Message m;
  m.kind = Message::Kind::connectivity;
  bus.broadcast_round(m, 0, 5, positions, alive);
  int heard = 0;
  bus.deliver_round_due(4, [&](std::size_t, const Message&) { ++heard; });
  assert_int_equal(heard, 0);
  bus.deliver_round_due(5, [&](std::size_t receiver, const Message& got) {
    assert_int_equal(receiver, 1);
    assert_true(got.kind == Message::Kind::connectivity);
    ++heard;
  });
  assert_int_equal(heard, 1);
  assert_true(deliver(bus, 100.0).empty());  // the round queue is not the time queue
}

void the_estimate_gap_is_the_largest_cell_gap(void** /*state*/) {
  // 1,003 cells (not a multiple of any vector width), C* = 1.
  const double required = 1.0;
  std::vector<double> estimated(1003);
  std::vector<double> truth(1003);
  for (std::size_t c = 0; c < estimated.size(); ++c) {
    truth[c] = 1.5 * std::sin(0.37 * static_cast<double>(c)) + 0.5;
    estimated[c] = truth[c] + 0.1 * std::cos(1.3 * static_cast<double>(c));
  }
  estimated[1002] = truth[1002] + 0.75;  // the largest excess, in the last cell
  truth[17] = 0.2;
  estimated[17] = 0.9;  // an excess of 0.7, below C* on both sides
  truth[40] = 0.9;
  estimated[40] = 0.1;  // the largest task error, 0.8, from an estimate below the truth
  double error = 0.0;
  double excess = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < estimated.size(); ++c) {
    excess = std::fmax(excess, estimated[c] - truth[c]);
    error = std::fmax(error, std::fabs(std::fmin(estimated[c], required) - std::fmin(truth[c], required)));
  }
  const dfcov::sim::EstimateGap gap =
      dfcov::sim::estimate_gap(estimated.data(), truth.data(), estimated.size(), required, -1e9);
  assert_true(gap.task_error == error);
  assert_true(gap.excess == excess);
  assert_close(gap.excess, 0.75, 1e-12, 0.0);
  assert_close(gap.task_error, 0.8, 1e-12, 0.0);
  // The excess never falls below what came before (the run's maximum so far).
  assert_true(dfcov::sim::estimate_gap(estimated.data(), truth.data(), estimated.size(), required, 5.0).excess == 5.0);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_other_live_agent_hears_once_in_order),
      cmocka_unit_test(a_delay_holds_messages_until_due_and_keeps_order),
      cmocka_unit_test(range_and_loss_drop_deliveries_and_count_them),
      cmocka_unit_test(rounds_are_due_by_round_not_by_time),
      cmocka_unit_test(the_estimate_gap_is_the_largest_cell_gap),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
