// Helpers shared by the C++ tests.
#pragma once

#include <gtest/gtest.h>

#include <string>

// Expects `stmt` to throw E whose message contains every one of the given fragments.
#define EXPECT_THROW_MSG(stmt, E, ...)                                   \
  do {                                                                   \
    try {                                                                \
      stmt;                                                              \
      ADD_FAILURE() << "expected " #E " from: " #stmt;                   \
    } catch (const E& e_) {                                              \
      for (const std::string& frag_ : {__VA_ARGS__})                     \
        EXPECT_NE(std::string(e_.what()).find(frag_), std::string::npos) \
            << "message: " << e_.what() << "\n  lacks: " << frag_;       \
    }                                                                    \
  } while (0)
