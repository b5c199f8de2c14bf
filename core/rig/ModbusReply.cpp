#include "rig/ModbusReply.h"

#include <cstring>

namespace ehss::rig {

ReplyVerdict checkReply(const std::uint8_t* rsp, int rspLen, const std::uint8_t* req, int expectData) noexcept {
    ReplyVerdict v;
    if (rspLen < 8) {
        v.check = ReplyCheck::Short;
        return v;
    }
    const auto tid = static_cast<std::uint16_t>((req[0] << 8) | req[1]);
    const std::uint8_t fc = req[7];
    v.transaction = static_cast<std::uint16_t>((rsp[0] << 8) | rsp[1]);
    v.protocol = (rsp[2] << 8) | rsp[3];
    v.unit = rsp[6];
    v.function = rsp[7];
    const auto behind = static_cast<std::uint16_t>(tid - v.transaction);
    if (v.transaction != tid && behind < 1024 && v.protocol == 0) {
        v.check = ReplyCheck::Stale;  // a late answer to an old request
        return v;
    }
    if (v.transaction != tid || v.protocol != 0 || v.unit != req[6]) {
        v.check = ReplyCheck::Foreign;
        return v;
    }
    if (v.function == (fc | 0x80)) {
        v.check = ReplyCheck::Exception;
        v.exceptionCode = rspLen > 8 ? rsp[8] : 0;
        return v;
    }
    if (v.function != fc) {
        v.check = ReplyCheck::WrongFunction;
        return v;
    }
    if (expectData >= 0) {
        if (rspLen < 9 || rsp[8] != expectData || rspLen < 9 + expectData) {
            v.check = ReplyCheck::WrongLength;
            v.dataBytes = rspLen >= 9 ? rsp[8] : -1;
        }
    } else if (rspLen < 12 || std::memcmp(rsp + 8, req + 8, 4) != 0) {
        v.check = ReplyCheck::NoEcho;
    }
    return v;
}

void decodeRegisters(const std::uint8_t* rsp, int count, std::uint16_t* out) noexcept {
    for (int i = 0; i < count; ++i) {
        out[i] = static_cast<std::uint16_t>((rsp[9 + 2 * i] << 8) | rsp[10 + 2 * i]);
    }
}

}  // namespace ehss::rig
