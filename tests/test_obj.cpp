// Tests for the obj module (to be written).
#include <catch2/catch.hpp>

TEST_CASE("obj placeholder", "[obj]") { SUCCEED(); }
