#include "mopred/db/sha256.hpp"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "db_test_util.hpp"

using mopred::db::sha256_hex;

// NIST FIPS 180-2 / CAVS example vectors.
TEST(db_sha256, known_vectors) {
  EXPECT_EQ(sha256_hex(std::string_view("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex(std::string_view("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(std::string_view("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string_view("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu")),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(db_sha256, incremental_equals_one_shot_at_every_split) {
  std::string text;
  for (int i = 0; i < 300; ++i) text += static_cast<char>('a' + i % 26);
  const std::string whole = sha256_hex(text);
  for (std::size_t cut = 0; cut <= text.size(); cut += 7) {
    mopred::db::Sha256 h;
    h.update(std::string_view(text).substr(0, cut));
    h.update(std::string_view(text).substr(cut));
    const auto d = h.finish();
    std::string hex;
    for (auto b : d) {
      static const char* digits = "0123456789abcdef";
      hex += digits[b >> 4];
      hex += digits[b & 15];
    }
    EXPECT_EQ(hex, whole) << "split at " << cut;
  }
}

TEST(db_sha256, file_digest_and_missing_file) {
  mopred::dbtest::ScratchDir dir("sha");
  {
    std::ofstream(dir.file("abc.txt"), std::ios::binary) << "abc";
  }
  EXPECT_EQ(mopred::db::sha256_file(dir.file("abc.txt")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_THROW((void)mopred::db::sha256_file(dir.file("absent.txt")), mopred::Error);
}
