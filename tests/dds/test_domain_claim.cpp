// DomainClaim (firmware/dds/include/dfcov/dds/domain_claim.hpp): the domain a process-mode run
// takes when no --domain-id is given, and the private domain of a DDS test. Two claims from the same start (two runs whose pids agree modulo 99)
// get different domains; a domain comes free when its claim ends; when every domain of the range
// is held, the claim says so and falls back to the start's own.
#include <memory>
#include <vector>

#include "dfcov/dds/domain_claim.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using dfcov::dds::DomainClaim;

constexpr const char* kLockPrefix = "/tmp/dfcov-test-domain-claim-";

// A range far from dfsim's 1..99 and the DDS tests' 100..199, so a run beside this test is
// not disturbed.
constexpr std::uint32_t kFirst = 210;
constexpr std::uint32_t kCount = 3;

void claims_from_one_start_get_different_domains(void** /*state*/) {
  std::vector<std::unique_ptr<DomainClaim>> claims;
  for (std::uint32_t k = 0; k < kCount; ++k) {
    claims.push_back(std::make_unique<DomainClaim>(kLockPrefix, kFirst, kCount, 4));
    assert_true(claims.back()->held());
  }
  // Start 4 of a range of 3 is its second domain; the others follow in order, wrapping.
  assert_int_equal(claims[0]->domain(), kFirst + 1);
  assert_int_equal(claims[1]->domain(), kFirst + 2);
  assert_int_equal(claims[2]->domain(), kFirst + 0);
  // Every domain held: not held, the start's own domain.
  const DomainClaim full(kLockPrefix, kFirst, kCount, 4);
  assert_false(full.held());
  assert_int_equal(full.domain(), kFirst + 1);
  // The second run ends: its domain is the next claim's.
  claims[1].reset();
  const DomainClaim again(kLockPrefix, kFirst, kCount, 4);
  assert_true(again.held());
  assert_int_equal(again.domain(), kFirst + 2);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(claims_from_one_start_get_different_domains),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
