/// The driver that runs a libFuzzer harness without libFuzzer: LLVMFuzzerInitialize once, then
/// LLVMFuzzerTestOneInput on every file named on the command line, in order. CMake builds each
/// harness of fuzz/ with it (gcc, no sanitizers) and ctest replays the harness's seeds
/// (`FuzzReplay.<harness>`), so that a harness keeps compiling against the library it fuzzes and
/// its seeds keep passing on every CI run; the fuzzing itself is scripts/fuzz.sh (clang-14).
/// A finding (an exception other than InputError escaping, an abort) ends the process abnormally.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv);
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  LLVMFuzzerInitialize(&argc, &argv);
  int inputs = 0;
  for (int i = 1; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "fuzz replay: cannot read %s\n", argv[i]);
      return 2;
    }
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++inputs;
  }
  std::printf("fuzz replay: %d inputs, no finding\n", inputs);
  return inputs > 0 ? 0 : 2;
}
