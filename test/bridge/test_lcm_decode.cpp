#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "passive_force_control/bridge/lcm_decode.h"

namespace pfc = passive_force_control::bridge;

namespace {

template <class T>
std::vector<uint8_t> encode(const T& msg) {
  std::vector<uint8_t> buf(msg.getEncodedSize());
  EXPECT_EQ(msg.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

pfc_lcm::vehicle_state_t sampleState() {
  pfc_lcm::vehicle_state_t s{};
  s.step = 42;
  s.seq = 7;
  s.stamp = 0.415;
  s.sent_time = 0.42;
  s.position[0] = 1.0;
  s.position[2] = 1.6;
  s.velocity[1] = -0.3;
  s.orientation[0] = 1.0;
  s.angular_velocity[2] = 0.1;
  return s;
}

pfc_lcm::rotor_speeds_t sampleSpeeds(int count) {
  pfc_lcm::rotor_speeds_t r{};
  r.step = 3;
  r.seq = 3;
  r.stamp = 0.03;
  r.count = count;
  r.speeds.assign(count, 541.0);
  return r;
}

void writeInt32(std::vector<uint8_t>* buf, int offset, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  (*buf)[offset] = static_cast<uint8_t>(u >> 24);
  (*buf)[offset + 1] = static_cast<uint8_t>(u >> 16);
  (*buf)[offset + 2] = static_cast<uint8_t>(u >> 8);
  (*buf)[offset + 3] = static_cast<uint8_t>(u);
}

}  // namespace

TEST(LcmDecode, WholeStateDecodes) {
  const auto buf = encode(sampleState());
  pfc_lcm::vehicle_state_t out{};
  ASSERT_EQ(pfc::decodeVehicleState(buf.data(), static_cast<int>(buf.size()), &out),
            pfc::DecodeStatus::kOk);
  EXPECT_EQ(out.step, 42);
  EXPECT_EQ(out.seq, 7);
  EXPECT_DOUBLE_EQ(out.position[2], 1.6);
  EXPECT_DOUBLE_EQ(out.velocity[1], -0.3);
}

TEST(LcmDecode, EveryTruncationOfAStateIsRejected) {
  const auto buf = encode(sampleState());
  for (int size = 0; size < static_cast<int>(buf.size()); ++size) {
    pfc_lcm::vehicle_state_t out{};
    EXPECT_EQ(pfc::decodeVehicleState(buf.data(), size, &out), pfc::DecodeStatus::kTruncated)
        << "size " << size;
  }
}

TEST(LcmDecode, EveryTruncationOfACommandIsRejected) {
  pfc_lcm::attitude_thrust_t cmd{};
  cmd.step = 5;
  cmd.thrust = 14.7;
  const auto buf = encode(cmd);
  for (int size = 0; size < static_cast<int>(buf.size()); ++size) {
    pfc_lcm::attitude_thrust_t out{};
    EXPECT_EQ(pfc::decodeAttitudeThrust(buf.data(), size, &out), pfc::DecodeStatus::kTruncated)
        << "size " << size;
  }
  pfc_lcm::attitude_thrust_t out{};
  ASSERT_EQ(pfc::decodeAttitudeThrust(buf.data(), static_cast<int>(buf.size()), &out),
            pfc::DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(out.thrust, 14.7);
}

TEST(LcmDecode, TrailingBytesAreRejected) {
  auto buf = encode(sampleState());
  buf.push_back(0);
  pfc_lcm::vehicle_state_t out{};
  EXPECT_EQ(pfc::decodeVehicleState(buf.data(), static_cast<int>(buf.size()), &out),
            pfc::DecodeStatus::kTrailingBytes);
}

TEST(LcmDecode, AnotherTypeIsRejectedByItsFingerprint) {
  const auto buf = encode(sampleState());
  pfc_lcm::attitude_thrust_t out{};
  EXPECT_EQ(pfc::decodeAttitudeThrust(buf.data(), static_cast<int>(buf.size()), &out),
            pfc::DecodeStatus::kWrongType);
  const auto speeds = encode(sampleSpeeds(6));
  pfc_lcm::vehicle_state_t state{};
  EXPECT_EQ(pfc::decodeVehicleState(speeds.data(), static_cast<int>(speeds.size()), &state),
            pfc::DecodeStatus::kWrongType);
}

TEST(LcmDecode, NullBufferIsRejected) {
  pfc_lcm::vehicle_state_t out{};
  EXPECT_EQ(pfc::decodeVehicleState(nullptr, 0, &out), pfc::DecodeStatus::kTruncated);
}

TEST(LcmDecode, RotorSpeedsWithTheirCountDecode) {
  const auto buf = encode(sampleSpeeds(6));
  pfc_lcm::rotor_speeds_t out{};
  ASSERT_EQ(pfc::decodeRotorSpeeds(buf.data(), static_cast<int>(buf.size()), 6, &out),
            pfc::DecodeStatus::kOk);
  ASSERT_EQ(out.speeds.size(), 6u);
  EXPECT_DOUBLE_EQ(out.speeds[5], 541.0);
}

TEST(LcmDecode, ImpossibleRotorCountsAreRejectedBeforeAllocating) {
  auto buf = encode(sampleSpeeds(6));
  constexpr int kCountOffset = 32;
  for (int32_t count : {-1, -2147483647 - 1, 7, 1000000000}) {
    writeInt32(&buf, kCountOffset, count);
    pfc_lcm::rotor_speeds_t out{};
    EXPECT_EQ(pfc::decodeRotorSpeeds(buf.data(), static_cast<int>(buf.size()), 6, &out),
              pfc::DecodeStatus::kBadArrayLength)
        << "count " << count;
  }
  // A count that disagrees with the packet size.
  writeInt32(&buf, kCountOffset, 3);
  pfc_lcm::rotor_speeds_t out{};
  EXPECT_EQ(pfc::decodeRotorSpeeds(buf.data(), static_cast<int>(buf.size()), 6, &out),
            pfc::DecodeStatus::kTrailingBytes);
  const auto full = encode(sampleSpeeds(6));
  for (int size = 0; size < static_cast<int>(full.size()); ++size) {
    EXPECT_EQ(pfc::decodeRotorSpeeds(full.data(), size, 6, &out), pfc::DecodeStatus::kTruncated)
        << "size " << size;
  }
}

TEST(LcmDecode, WorldStatusStringLengthIsChecked) {
  pfc_lcm::world_status_t status{};
  status.step = 10;
  status.detail = "lockstep timeout";
  auto buf = encode(status);
  pfc_lcm::world_status_t out{};
  ASSERT_EQ(pfc::decodeWorldStatus(buf.data(), static_cast<int>(buf.size()), &out),
            pfc::DecodeStatus::kOk);
  EXPECT_EQ(out.detail, "lockstep timeout");
  constexpr int kLengthOffset = 42;
  for (int32_t length : {0, -5, 1 << 30}) {
    auto bad = buf;
    writeInt32(&bad, kLengthOffset, length);
    const pfc::DecodeStatus s =
        pfc::decodeWorldStatus(bad.data(), static_cast<int>(bad.size()), &out);
    EXPECT_NE(s, pfc::DecodeStatus::kOk) << "length " << length;
  }
  auto unterminated = buf;
  unterminated.back() = 'x';
  EXPECT_EQ(
      pfc::decodeWorldStatus(unterminated.data(), static_cast<int>(unterminated.size()), &out),
      pfc::DecodeStatus::kBadArrayLength);
}

TEST(LcmDecode, RandomGarbageNeverDecodes) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> size_dist(0, 200);
  std::uniform_int_distribution<int> byte_dist(0, 255);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> buf(size_dist(rng));
    for (auto& b : buf) {
      b = static_cast<uint8_t>(byte_dist(rng));
    }
    const int size = static_cast<int>(buf.size());
    pfc_lcm::vehicle_state_t state{};
    pfc_lcm::rotor_speeds_t speeds{};
    pfc_lcm::attitude_thrust_t cmd{};
    pfc_lcm::world_status_t status{};
    EXPECT_NE(pfc::decodeVehicleState(buf.data(), size, &state), pfc::DecodeStatus::kOk);
    EXPECT_NE(pfc::decodeRotorSpeeds(buf.data(), size, 6, &speeds), pfc::DecodeStatus::kOk);
    EXPECT_NE(pfc::decodeAttitudeThrust(buf.data(), size, &cmd), pfc::DecodeStatus::kOk);
    EXPECT_NE(pfc::decodeWorldStatus(buf.data(), size, &status), pfc::DecodeStatus::kOk);
  }
}

TEST(LcmDecode, GarbageBehindAValidFingerprintIsSafe) {
  // Keep the rotor_speeds fingerprint, randomize the rest: the decoder must not allocate
  // what the count claims, and must never accept a size mismatch.
  const auto valid = encode(sampleSpeeds(6));
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte_dist(0, 255);
  std::uniform_int_distribution<int> size_dist(8, 120);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> buf(valid.begin(), valid.begin() + 8);
    buf.resize(size_dist(rng));
    for (std::size_t i = 8; i < buf.size(); ++i) {
      buf[i] = static_cast<uint8_t>(byte_dist(rng));
    }
    pfc_lcm::rotor_speeds_t out{};
    const pfc::DecodeStatus s =
        pfc::decodeRotorSpeeds(buf.data(), static_cast<int>(buf.size()), 6, &out);
    if (s == pfc::DecodeStatus::kOk) {
      EXPECT_EQ(static_cast<int>(buf.size()), 36 + 8 * out.count);
      EXPECT_LE(out.count, 6);
    }
  }
}
