#pragma once
// The checks of one Modbus TCP reply against the request it answers, and the registers of a
// read reply: pure functions of the bytes, so the decoding the hardware backend trusts is
// tested and fuzzed without a socket (tests/fuzz/FuzzModbusReply.cpp).
//
// A frame is an MBAP header (transaction id, protocol id 0, length, unit id) followed by the
// PDU (function code, data), as libmodbus's modbus_receive_confirmation returns it.
#include <cstdint>

namespace ehss::rig {

enum class ReplyCheck {
    Ok,
    Short,          // fewer than 8 bytes: no function code
    Stale,          // the answer to one of the last 1024 requests: skip it and read on
    Foreign,        // another transaction, protocol or unit
    Exception,      // the function code with bit 7 set: a Modbus exception
    WrongFunction,  // another function code
    WrongLength,    // a read reply whose byte count or length differs from the request's
    NoEcho,         // a write reply that does not repeat the address and quantity
};

struct ReplyVerdict {
    ReplyCheck check = ReplyCheck::Ok;
    std::uint16_t transaction = 0;
    int protocol = 0;
    int unit = 0;
    int function = 0;
    int exceptionCode = 0;  // Exception: the code (0 if the reply stops before it)
    int dataBytes = -1;     // WrongLength: the byte count the reply announces (-1: none)
};

// rsp: the rspLen bytes of a reply. req: the request (MBAP header, function, then at least
// 4 PDU bytes). expectData: the data bytes a read reply must carry (byte count at rsp[8],
// data from rsp[9]), or -1 for a write whose reply echoes the 4 bytes after the function code.
ReplyVerdict checkReply(const std::uint8_t* rsp, int rspLen, const std::uint8_t* req, int expectData) noexcept;

// count big-endian registers of a read reply that checkReply passed (from byte 9) into out.
void decodeRegisters(const std::uint8_t* rsp, int count, std::uint16_t* out) noexcept;

}  // namespace ehss::rig
