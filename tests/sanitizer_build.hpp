#pragma once
// Which sanitizer this build runs under (scripts/sanitize.sh builds build-asan/ and build-tsan/
// with -DMPBENCH_SANITIZE), for the few checks that mean nothing under one. Every use skips or
// changes a check with its reason; a sanitizer finding is never skipped here, it is fixed.
namespace mpb::testing_support {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#if defined(__SANITIZE_THREAD__)
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif
inline constexpr bool kSanitized = kAddressSanitizer || kThreadSanitizer;

}  // namespace mpb::testing_support
