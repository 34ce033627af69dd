#pragma once
// Debian's libfastrtps 2.9 deletes its statistics reader through a base
// pointer of another size, which AddressSanitizer reports as
// new-delete-type-mismatch inside the library; and its DDS-Security
// handshake (PKIDH::begin_handshake_reply, on a peer it refuses) leaks
// OpenSSL objects. Programs that use Fast DDS include this header once (in
// their main file) to turn off that one check and to suppress leaks of
// libcrypto allocations (slat itself does not call OpenSSL; with the default
// fast unwinding the stacks end inside libcrypto, which has no frame pointers,
// so the suppression names the library, not the Fast DDS function).
#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __asan_default_options();  // NOLINT
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
extern "C" const char* __lsan_default_suppressions();  // NOLINT
extern "C" const char* __lsan_default_suppressions() { return "leak:libcrypto.so\n"; }
#endif
