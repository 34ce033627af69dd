# slat-lola-emulator: LoLA's socket and msgpack at 83 Hz, for tests and PCs.
slat_executable(slat-lola-emulator SOURCES main.cpp DEPS slat::motion_lola CLI11::CLI11)
