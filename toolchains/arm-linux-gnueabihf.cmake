# Cross build for 32-bit ARM Linux boards with a hardware FPU (Raspberry Pi 2/3 in 32-bit mode,
# BeagleBone) with Debian's g++-arm-linux-gnueabihf. Run results with qemu-arm-static.
# Libraries (Cyclone DDS, toml++) come from Debian multiarch (:armhf packages) under
# /usr/lib/arm-linux-gnueabihf; idlc runs on the build machine (see aarch64-linux-gnu.cmake).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
# Guest root / (libc6:armhf, a dependency of the armhf Cyclone), as in aarch64-linux-gnu.cmake:
# the cross compiler's /usr/arm-linux-gnueabihf loader with the multiarch libc hangs threads.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm-static -L /)
# The host's arithmetic, as in aarch64-linux-gnu.cmake (armhf's VFPv3 has no FMA; this keeps
# it so on a board built with -mfpu=neon-vfpv4).
set(CMAKE_C_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu)
