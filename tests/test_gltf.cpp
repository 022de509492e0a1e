// Tests for the gltf module (to be written).
#include <catch2/catch.hpp>

TEST_CASE("gltf placeholder", "[gltf]") { SUCCEED(); }
