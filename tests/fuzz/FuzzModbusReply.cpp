// fuzz_modbus_reply: a Modbus TCP reply frame as the hardware backend checks and decodes it
// (rig/ModbusReply.h, then each sensor's SignalMap decode and scaling). Input: byte 0 picks the
// register map (built-in virtual rig or a shipped example) and the transaction (FC3, FC4, FC23
// read/write, FC16 write, FC5 coil), bytes 1-2 the request's transaction id, the rest is the
// reply. A reply that passes the checks must carry every register the request asked for.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "FuzzSupport.h"
#include "rig/ModbusReply.h"
#include "rig/RegisterMap.h"

namespace {

using namespace ehss::rig;

const std::vector<RegisterMap>& maps() {
    static const std::vector<RegisterMap> m = {
        RegisterMap::defaultMap(),
        RegisterMap::loadFile(EHSS_SOURCE_DIR "/resources/register-maps/example-beckhoff-bk9000.json"),
        RegisterMap::loadFile(EHSS_SOURCE_DIR "/resources/register-maps/example-coupler-input-image.json"),
    };
    return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 3) return 0;
    const RegisterMap& map = maps()[(data[0] & 0x0F) % maps().size()];
    const int kind = (data[0] >> 4) % 5;
    const RegisterMap::Block holding = map.readBlock(RegisterType::Holding);
    const RegisterMap::Block input = map.readBlock(RegisterType::Input);
    const RegisterMap::Block write = map.writeBlock();
    // The request as ModbusBackend builds it: MBAP header, function, the first PDU bytes.
    static constexpr std::uint8_t kFunction[5] = {3, 4, 23, 16, 5};
    const RegisterMap::Block& read = kind == 1 ? input : holding;
    const int start = kind == 3 ? write.start : kind == 4 ? map[SignalId::Enable].address : read.start;
    const int count = kind == 3 ? write.count : kind == 4 ? 0xFF00 : read.count;
    std::array<std::uint8_t, 12> req = {data[1], data[2], 0, 0, 0, 6, static_cast<std::uint8_t>(map.unitId),
                                        kFunction[kind], static_cast<std::uint8_t>(start >> 8),
                                        static_cast<std::uint8_t>(start), static_cast<std::uint8_t>(count >> 8),
                                        static_cast<std::uint8_t>(count)};
    const int expectData = kind <= 2 ? 2 * read.count : -1;
    // The reply in a buffer of the backend's size (libmodbus never returns more than 260 bytes).
    std::array<std::uint8_t, 260> rsp{};
    const int len = static_cast<int>(std::min<std::size_t>(size - 3, rsp.size()));
    std::copy(data + 3, data + 3 + len, rsp.begin());
    const ReplyVerdict v = checkReply(rsp.data(), len, req.data(), expectData);
    if (v.check != ReplyCheck::Ok || expectData < 0) return 0;
    if (len < 9 + expectData || rsp[8] != expectData || v.transaction != ((data[1] << 8) | data[2])) {
        std::fprintf(stderr, "fuzz: reply of %d bytes accepted for %d data bytes\n", len, expectData);
        std::abort();
    }
    std::array<std::uint16_t, 128> image{};
    decodeRegisters(rsp.data(), read.count, image.data());
    for (int id = 0; id < kSensorCount; ++id) {
        const SignalMap& s = map.entries[static_cast<std::size_t>(id)];
        if (!s.present || s.type == RegisterType::Coil || (s.type == RegisterType::Input) != (kind == 1)) continue;
        const int offset = s.address - read.start;
        if (offset < 0 || offset + s.width() > read.count) {
            std::fprintf(stderr, "fuzz: %s at %d outside the block [%d, +%d)\n", signalName(static_cast<SignalId>(id)),
                         s.address, read.start, read.count);
            std::abort();
        }
        (void)s.toEngineering(s.decode(image.data() + offset));
    }
    return 0;
}
