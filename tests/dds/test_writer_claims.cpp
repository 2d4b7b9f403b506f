// WriterClaims (firmware/dds detail/writer_claims.hpp) on its own, no DDS: who holds an id,
// when another writer is a conflict and when a take-over, that each rival counts once, the own
// id, and the capacity.
#include <cstdint>

#include "dfcov/dds/detail/writer_claims.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::dds::detail::kMaxClaimedIds;
using dfcov::dds::detail::WriterClaims;

const auto kHolderPresent = [](WriterClaims::Handle) { return true; };
const auto kHolderGone = [](WriterClaims::Handle) { return false; };

void the_first_writer_holds_and_a_second_present_one_conflicts_once(void** /*state*/) {
  WriterClaims claims;
  assert_false(claims.offer(2, 100, kHolderPresent).new_conflict);
  assert_false(claims.offer(2, 100, kHolderPresent).new_conflict);  // the holder again
  assert_true(claims.offer(2, 200, kHolderPresent).new_conflict);   // a twin
  assert_false(claims.offer(2, 200, kHolderPresent).new_conflict);  // the same twin: counted once
  assert_false(claims.offer(2, 100, kHolderPresent).new_conflict);  // the holder keeps the id
  assert_true(claims.offer(2, 300, kHolderPresent).new_conflict);   // a third writer
  assert_false(claims.offer(3, 200, kHolderPresent).new_conflict);  // other ids are their own
}

void a_writer_replacing_one_that_left_takes_over(void** /*state*/) {
  WriterClaims claims;
  (void)claims.offer(2, 100, kHolderPresent);
  int asked = 0;
  const auto gone = [&](WriterClaims::Handle h) {
    ++asked;
    assert_int_equal(h, 100);  // the middleware is asked about the holder, not the newcomer
    return false;
  };
  assert_false(claims.offer(2, 200, gone).new_conflict);  // a restarted robot
  assert_int_equal(asked, 1);
  assert_false(claims.offer(2, 200, kHolderPresent).new_conflict);  // now the holder
  assert_true(claims.offer(2, 100, kHolderPresent).new_conflict);   // the old one is back: a rival
}

void the_own_id_belongs_to_the_own_writer_for_good(void** /*state*/) {
  WriterClaims claims;
  claims.hold_own(1, 50);
  // Even if the middleware does not list our own writer as matched, nobody takes our id.
  assert_true(claims.offer(1, 60, kHolderGone).new_conflict);
  assert_false(claims.offer(1, 60, kHolderGone).new_conflict);
  claims.clear();
  assert_false(claims.offer(1, 60, kHolderGone).new_conflict);  // a fresh start forgets
}

void ids_beyond_the_capacity_are_not_judged(void** /*state*/) {
  WriterClaims claims;
  for (std::uint32_t id = 1; id <= kMaxClaimedIds; ++id) (void)claims.offer(id, id, kHolderPresent);
  const std::uint32_t extra = static_cast<std::uint32_t>(kMaxClaimedIds) + 1;
  assert_false(claims.offer(extra, 1, kHolderPresent).new_conflict);
  assert_false(claims.offer(extra, 2, kHolderPresent).new_conflict);
  assert_int_equal(claims.untracked(), 2);
  assert_true(claims.offer(1, 999, kHolderPresent).new_conflict);  // tracked ids still are
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_first_writer_holds_and_a_second_present_one_conflicts_once),
      cmocka_unit_test(a_writer_replacing_one_that_left_takes_over),
      cmocka_unit_test(the_own_id_belongs_to_the_own_writer_for_good),
      cmocka_unit_test(ids_beyond_the_capacity_are_not_judged),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
