#pragma once
// Debian's libfastrtps 2.9 deletes its statistics reader through a base
// pointer of another size, which AddressSanitizer reports as
// new-delete-type-mismatch inside the library. Programs that use Fast DDS
// include this header once (in their main file) to turn that one check off.
#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __asan_default_options();  // NOLINT
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif
