// The QEMU mps2-an386 board: semihosting console and files, the instruction clock, stack painting.
// Bare metal, no heap, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>

namespace board {

// ---- semihosting (ARM's host I/O calls, served by QEMU with -semihosting) ----------------------
void write(const char* text);                 // to the console
void writeLine(const char* text);             // text + "\n"
void writeInt(const char* label, int64_t v);  // "label v\n"
int open(const char* path, bool for_write);   // host file; -1 on failure
// Whole count read / written, false otherwise (end of file included).
bool read(int fd, void* buf, size_t n, size_t* got);
bool writeFile(int fd, const void* buf, size_t n);
void close(int fd);
// The command line given by -semihosting-config arg=...; "" if none.
const char* commandLine();
[[noreturn]] void exit(int code);

// ---- instruction clock -------------------------------------------------------------------------
// CMSDK APB timer 0 counting down at the 25 MHz system clock. Under `qemu -icount shift=0` one
// instruction is 1 ns of virtual time, so one tick is 40 instructions (QEMU counts instructions
// exactly but does not model cycles: these are instructions, not cycles).
void startClock();
uint32_t ticks();  // increasing
constexpr uint32_t kInstructionsPerTick = 40;

// ---- stack high-water by painting --------------------------------------------------------------
// Fills the free stack below the caller's frame with a pattern; stackUsed() then tells how deep
// anything called since went (bytes below the painted point).
void paintStack();
size_t stackUsed();

}  // namespace board
