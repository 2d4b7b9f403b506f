# Cross build for 64-bit ARM Linux boards (Raspberry Pi 4/5, Jetson) with Debian's
# g++-aarch64-linux-gnu. Libraries come from Debian multiarch (:arm64 packages) under
# /usr/lib/aarch64-linux-gnu; tests run under qemu-user.
# Cyclone DDS: CMAKE_LIBRARY_ARCHITECTURE makes find_package(CycloneDDS) read the arm64 package's
# /usr/lib/aarch64-linux-gnu/cmake/CycloneDDS (libddsc for the target), while Cyclone's
# idlc_generate, seeing CMAKE_CROSSCOMPILING, looks idlc up as a host program (/usr/bin/idlc from
# cyclonedds-tools): the generated C is the same for every architecture.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# qemu's guest root is / (the multiarch libc6:arm64 and its /lib/ld-linux-aarch64.so.1), not the
# cross compiler's /usr/aarch64-linux-gnu: with that prefix qemu took the cross package's ld.so
# but the libc its ld.so.cache names (libc6:arm64, another build of glibc), and every program's
# first pthread_create spun for good in the mismatched loader's thread-stack list.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L /)
# No fused multiply-add unless the source asks for one: GCC contracts a*b + c into an FMA by
# default on aarch64 (x86-64 has no FMA in its baseline, so the host never does). One expression
# then rounds differently where it was fused and where it was not, and values the tests compare
# bit for bit (the round time stamps t_k + r·T/R, the work-area sums) differ in the last bit;
# with the flag the target computes what the host computes.
set(CMAKE_C_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")
# Never pick the build machine's own libraries by mistake.
set(CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu)
