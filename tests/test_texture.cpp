// Tests for the texture module (to be written).
#include <catch2/catch.hpp>

TEST_CASE("texture placeholder", "[texture]") { SUCCEED(); }
