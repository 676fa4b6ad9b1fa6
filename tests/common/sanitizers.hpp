#pragma once
/// @file sanitizers.hpp
/// Whether the test binary runs under AddressSanitizer (scripts/test_sanitize.sh): its
/// allocator keeps freed memory in a quarantine, so resident-memory growth says nothing there.

namespace motomu::test_support {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

}  // namespace motomu::test_support
