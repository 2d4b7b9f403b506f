// Values from the wire that a C++ type cannot hold as they are: an IDL boolean is one byte, and
// a participant may send any byte in it. Found by fuzz_dds_samples (UBSan: "load of value 134,
// which is not a valid value for type 'bool'").
#include <cstring>

#include "dfcov/agent/conversions.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

void any_nonzero_byte_of_a_boolean_is_true(void** /*state*/) {
  for (const unsigned char byte : {0x00, 0x01, 0x02, 0x86, 0xFF}) {
    dfcov_msg_WaypointClaim claim{};
    claim.source_id = 3;
    std::memcpy(&claim.active, &byte, 1);
    assert_int_equal(dfcov::agent::from_msg(claim).active, byte != 0);
    dfcov_msg_EStop stop{};
    std::memcpy(&stop.engaged, &byte, 1);
    assert_int_equal(dfcov::agent::wire_bool(stop.engaged), byte != 0);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(any_nonzero_byte_of_a_boolean_is_true),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
