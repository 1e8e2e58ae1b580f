// The seal of the files the program trusts later: any change of a byte, a truncation, a file
// of another kind or identity is seen; a file from before seals is told apart (legacy).
#include "metaacl/store/sealed_file.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "metaacl/store/sqlite.hpp"

namespace metaacl::store {
namespace {

std::vector<std::uint8_t> payload() {
  std::vector<std::uint8_t> bytes(100);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 7);
  return bytes;
}

std::string failure(SealedKind kind, const std::vector<std::uint8_t>& bytes) {
  try {
    unseal(kind, bytes);
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

TEST(SealedFile, RoundTripsPayloadAndIdentity) {
  const auto sealed = seal(SealedKind::kRunRecord, 0x1234, payload());
  EXPECT_EQ(sealed.size(), payload().size() + 40);
  const Unsealed back = unseal(SealedKind::kRunRecord, sealed);
  EXPECT_FALSE(back.legacy);
  EXPECT_EQ(back.identity, 0x1234u);
  EXPECT_EQ(back.payload, payload());
}

TEST(SealedFile, SeesEveryChangedByte) {
  const auto sealed = seal(SealedKind::kTape, 7, payload());
  for (std::size_t i = 8; i < sealed.size(); ++i) {  // the magic's bytes make it legacy
    for (const std::uint8_t flip : {0x01, 0x80}) {
      auto changed = sealed;
      changed[i] ^= flip;
      EXPECT_NE(failure(SealedKind::kTape, changed), "") << "byte " << i;
    }
  }
}

TEST(SealedFile, SeesTwoSignFlipsThatAPlainMultiplyHashWouldNot) {
  std::vector<std::uint8_t> data(64, 0);
  const std::uint64_t before = checksum64(data);
  data[7] ^= 0x80;  // the sign bits of two doubles
  data[15] ^= 0x80;
  EXPECT_NE(checksum64(data), before);
}

TEST(SealedFile, RefusesTruncatedOtherKindAndReportsLegacy) {
  const auto sealed = seal(SealedKind::kHistorySnapshot, 7, payload());
  const std::vector<std::uint8_t> truncated(sealed.begin(), sealed.end() - 9);
  EXPECT_NE(failure(SealedKind::kHistorySnapshot, truncated).find("truncated"), std::string::npos);
  EXPECT_NE(failure(SealedKind::kRunRecord, sealed).find("a history snapshot, not a run record"),
            std::string::npos);
  const Unsealed old = unseal(SealedKind::kRunRecord, payload());
  EXPECT_TRUE(old.legacy);
  EXPECT_EQ(old.payload, payload());
  EXPECT_TRUE(unseal(SealedKind::kRunRecord, {}).legacy);
}

}  // namespace
}  // namespace metaacl::store
