// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet web`: the access token, and which addresses may serve without one.

#include <string>
#include <string_view>

namespace cellnet::cli {

/// True when `given` equals `expected`. The time taken depends on the lengths only, never on where the two
/// differ, so a client cannot guess the token a character at a time.
bool tokens_equal(std::string_view given, std::string_view expected);

/// A fresh token: 32 hexadecimal digits from the system's random source.
/// @note Blocks only as long as reading /dev/urandom does.
std::string generate_token();

/// True when `address` is a loopback address (127.0.0.0/8, ::1) or `localhost`.
bool is_loopback_address(std::string_view address);

/// The token a request carries: `Authorization: Bearer T`, the `token` query parameter, or the page's cookie
/// `cellnet_token` (in that order); "" when none.
std::string token_of_request(std::string_view authorization, std::string_view target, std::string_view cookie);

}  // namespace cellnet::cli
