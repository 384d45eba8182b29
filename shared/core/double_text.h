// Doubles as text that reads back bit for bit, in the core (native and WebAssembly).  Natively (libstdc++)
// std::to_chars / std::from_chars: the shortest round-trip form (Ryu) and exact parsing.  Emscripten's libc++
// has neither for floating point, so there the text is the first of printf's %.15g, %.16g, %.17g that strtod
// (correctly rounded in musl) reads back to the same double: it round-trips too, and is the shortest except
// in rare cases where a 16-digit form other than the correctly rounded one would do.
#pragma once

#include <string>
#include <string_view>

namespace bf {

// Appends the text of finite or non-finite d ("inf", "-inf", "nan" for the latter).
void appendDouble(std::string& out, double d);

// The whole of `text` as a decimal number: [+-] digits [. digits] [(e|E) [+-] digits] (no hex, no spaces), or
// inf / infinity / nan in any case (returned as such: the caller decides about non-finite values).  False
// when it is no number, or overflows (|value| beyond the largest double).
bool parseDouble(std::string_view text, double& out);

// The fallback forms, used where the standard library lacks floating-point to_chars / from_chars
// (Emscripten); exposed so that the native tests check them too.
void appendDoubleByPrintf(std::string& out, double d);
bool parseDoubleByStrtod(std::string_view text, double& out);

}  // namespace bf
