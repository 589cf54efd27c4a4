-- inslink.lua - a Wireshark / tshark dissector for the INS <-> EC word link
-- of interface.md, as `ins --pcap FILE` and `insmon --pcap FILE` capture it:
-- pcapng, link type DLT_USER0 (147), one packet per 4-byte word frame (or
-- per run of bytes the receiver's resynchronisation discarded), the
-- direction in the packet's flags (inbound = from the EC), microsecond time
-- stamps.
--
--   wireshark -X lua_script:tools/wireshark/inslink.lua FILE
--   tshark -X lua_script:tools/wireshark/inslink.lua -r FILE -V
--   tshark -X lua_script:tools/wireshark/inslink.lua -r FILE -T fields \
--       -e frame.number -e inslink.dir -e inslink.ef_name -e inslink.msg.type
--
-- What it shows, per packet: the frame (line code, word, check, an expert
-- note on a bad check or discarded bytes); an EF's name; a data word's place
-- in its message and the field it carries; the transfer it belongs to
-- (interface.md 4: SOM/SOTM, RTR, data, EOM, ACK/NAK; numbered per sender)
-- with the response time of each answer. On the EOM that completes a
-- message, the message reassembled from its words (a "Message" data tab):
-- type, count, the checks of 4.3, and every field in engineering units with
-- its encoding and raw value. Filter fields are under "inslink", e.g.
--   inslink.ef == 0x0002          inslink.ef_name == "SOTM"
--   inslink.msg.type == 1         inslink.att.roll > 10
--   inslink.resp_time > 1         inslink.check_ok == 0
--
-- Reassembly keeps state across packets: it is computed on the first pass
-- over the file (in order) and kept per packet, so later redissections
-- (clicking around in Wireshark) show the same.

local p = Proto("inslink", "INS-EC parallel interface (interface.md)")

local LINE_DATA, LINE_EF = 0xD5, 0xE5
local DIR_EC2INS, DIR_INS2EC = 1, 2

local ef_names = {
    [0x0001] = "SOM", [0x0002] = "SOTM", [0x0003] = "RTR", [0x0004] = "EOM",
    [0x0005] = "ACK", [0x0006] = "NAK", [0x0101] = "ATTN1", [0x0102] = "ATTN2",
    [0x0104] = "ATTN4",
}
local type_names = {
    [0x01] = "attitude data periodic", [0x02] = "navigation data periodic",
    [0x03] = "time and status data", [0x04] = "test message", [0x05] = "select data",
    [0x06] = "NAVSAT data (not supported)",
}
local type_tags = { [1] = "ATT", [2] = "NAV", [3] = "TS", [4] = "TEST", [5] = "SELECT", [6] = "NAVSAT" }
local type_words = { [1] = 14, [2] = 15, [3] = 10, [4] = 11, [5] = 4 }
local test_pattern = { 0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00, 0x0F0F, 0xF0F0,
                       0x3333, 0xCCCC, 0x5555 }

-- ---- fields ----

local f = {}
f.dir = ProtoField.uint8("inslink.dir", "Direction", base.DEC,
                         { [1] = "EC -> INS", [2] = "INS -> EC" })
f.line = ProtoField.uint8("inslink.line", "Line code", base.HEX,
                          { [LINE_DATA] = "data word", [LINE_EF] = "external function" })
f.word = ProtoField.uint16("inslink.word", "Word", base.HEX)
f.check = ProtoField.uint8("inslink.check", "Check", base.HEX)
f.check_ok = ProtoField.bool("inslink.check_ok", "Check good")
f.ef = ProtoField.uint16("inslink.ef", "External function", base.HEX, ef_names)
f.ef_name = ProtoField.string("inslink.ef_name", "EF name")
f.data = ProtoField.uint16("inslink.data", "Data word", base.HEX)
f.discarded = ProtoField.bytes("inslink.discarded", "Bytes discarded by resynchronisation")
f.transfer = ProtoField.uint32("inslink.transfer", "Transfer")
f.sender = ProtoField.string("inslink.transfer.sender", "Transfer sender")
f.step = ProtoField.string("inslink.transfer.step", "Transfer step")
f.result = ProtoField.string("inslink.transfer.result", "Transfer result")
f.xmsg = ProtoField.string("inslink.transfer.msg", "Message the transfer carried")
f.resp_time = ProtoField.double("inslink.resp_time", "Response time (ms)")
f.resp_to = ProtoField.framenum("inslink.resp_to", "In answer to frame")
f.xfer_time = ProtoField.double("inslink.transfer.time", "Transfer time, SOM to ACK/NAK (ms)")
f.word_index = ProtoField.uint8("inslink.msg.word_index", "Word of the message")
f.word_field = ProtoField.string("inslink.msg.field", "Field carried")
f.msg_type = ProtoField.uint8("inslink.msg.type", "Message type", base.HEX, type_names)
f.msg_tag = ProtoField.string("inslink.msg.tag", "Message")
f.msg_count = ProtoField.uint8("inslink.msg.count", "Header word count")
f.msg_words = ProtoField.uint8("inslink.msg.words", "Words received")
f.msg_valid = ProtoField.bool("inslink.msg.valid", "Message valid (interface.md 4.3)")
f.msg_error = ProtoField.string("inslink.msg.error", "Validation failure")
f.test_first = ProtoField.uint16("inslink.msg.test_first", "Test word 2", base.HEX)
f.test_last = ProtoField.uint16("inslink.msg.test_last", "Test word N", base.HEX)

-- the message fields (msg.c's table): key, name, word, encoding, unit
local msg_fields = {
    [1] = {
        { "att.time_tag", "TIME_TAG", 3, "TIME32" },
        { "att.roll", "ROLL", 5, "BAM16s", "deg" },
        { "att.pitch", "PITCH", 6, "BAM16s", "deg" },
        { "att.heading", "HEADING", 7, "BAM16u", "deg" },
        { "att.roll_rate", "ROLL_RATE", 8, "RATE16", "deg/s" },
        { "att.pitch_rate", "PITCH_RATE", 9, "RATE16", "deg/s" },
        { "att.heading_rate", "HEADING_RATE", 10, "RATE16", "deg/s" },
        { "att.vel_north", "VEL_NORTH", 11, "VEL16", "ft/s" },
        { "att.vel_east", "VEL_EAST", 12, "VEL16", "ft/s" },
        { "att.vel_vertical", "VEL_VERTICAL", 13, "VEL16", "ft/s" },
    },
    [2] = {
        { "nav.time_tag", "TIME_TAG", 3, "TIME32" },
        { "nav.latitude", "LATITUDE", 5, "BAM32s", "deg" },
        { "nav.longitude", "LONGITUDE", 7, "BAM32s", "deg" },
        { "nav.vel_int_north", "VEL_INT_NORTH", 9, "DIST32", "ft" },
        { "nav.vel_int_east", "VEL_INT_EAST", 11, "DIST32", "ft" },
        { "nav.speed", "SPEED", 13, "SPEED16", "kt" },
        { "nav.status", "STATUS", 14, "RAW16" },
    },
    [3] = {
        { "ts.gmt", "GMT", 3, "TIME32" },
        { "ts.tgr", "TGR", 5, "TIME32" },
        { "ts.status", "STATUS", 7, "RAW16" },
        { "ts.bit_word", "BIT_WORD", 8, "RAW16" },
        { "ts.data_id", "DATA_ID", 9, "RAW16" },
    },
    [5] = {
        { "sel.data_id", "DATA_ID", 3, "RAW16" },
    },
}
local enc_words = { TIME32 = 2, BAM32s = 2, DIST32 = 2 }

for _, list in pairs(msg_fields) do
    for _, d in ipairs(list) do
        local key = "inslink." .. d[1]
        if d[4] == "TIME32" then
            f[d[1]] = ProtoField.uint32(key, d[2] .. " (ms of day)")
        elseif d[4] == "RAW16" then
            f[d[1]] = ProtoField.uint16(key, d[2], base.HEX)
        else
            f[d[1]] = ProtoField.double(key, d[2] .. " (" .. d[5] .. ")")
        end
    end
end
f.test_ok = ProtoField.bool("inslink.test.ok", "Test pattern matches")
f.test_bad = ProtoField.uint8("inslink.test.bad_words", "Test pattern words that differ")
f.sel_att = ProtoField.bool("inslink.sel.attitude", "Attitude selected")
f.sel_nav = ProtoField.bool("inslink.sel.navigation", "Navigation selected")

-- STATUS (3.6) bits, under either message
local status_bits = {
    { 0x0001, "communications enabled" }, { 0x0002, "initial BIT passed" },
    { 0x0004, "runtime BIT failure latched" }, { 0x0008, "turn in progress" },
    { 0x0010, "speed change in progress" }, { 0x0020, "fault injection active" },
    { 0x0040, "data extraction on" },
}
f.status_sea = ProtoField.uint8("inslink.status.sea_state", "Sea state of the defaults")

local flist = {}
for _, v in pairs(f) do
    flist[#flist + 1] = v
end
p.fields = flist

local e_bad_check = ProtoExpert.new("inslink.bad_check", "Bad check byte",
                                    expert.group.CHECKSUM, expert.severity.WARN)
local e_discarded = ProtoExpert.new("inslink.discarded_bytes",
                                    "Bytes discarded by the receiver's resynchronisation (link errors)",
                                    expert.group.MALFORMED, expert.severity.WARN)
local e_unknown_ef = ProtoExpert.new("inslink.unknown_ef", "Unknown external function",
                                     expert.group.PROTOCOL, expert.severity.WARN)
local e_unexpected = ProtoExpert.new("inslink.unexpected", "Not expected in this state",
                                     expert.group.SEQUENCE, expert.severity.NOTE)
local e_invalid = ProtoExpert.new("inslink.invalid_msg", "Invalid message (interface.md 4.3)",
                                  expert.group.MALFORMED, expert.severity.WARN)
local e_nak = ProtoExpert.new("inslink.nak", "Transfer refused (NAK)",
                              expert.group.RESPONSE_CODE, expert.severity.NOTE)
local e_attn = ProtoExpert.new("inslink.attn", "Attention (abort, initialization or disable)",
                               expert.group.SEQUENCE, expert.severity.NOTE)
p.experts = { e_bad_check, e_discarded, e_unknown_ef, e_unexpected, e_invalid, e_nak, e_attn }

local f_pkt_dir = Field.new("frame.packet_flags_direction")

-- ---- helpers (Lua 5.2 without relying on bit libraries) ----

local function bxor8(a, b)
    local r, bit = 0, 1
    for _ = 1, 8 do
        if (a % 2) ~= (b % 2) then
            r = r + bit
        end
        a, b, bit = math.floor(a / 2), math.floor(b / 2), bit * 2
    end
    return r
end

local function check_of(b0, b1, b2)
    return 255 - bxor8(bxor8(b0, b1), b2)
end

local function s16(u) return u >= 0x8000 and u - 0x10000 or u end
local function s32(u) return u >= 0x80000000 and u - 0x100000000 or u end

local function decode(enc, raw)
    if enc == "BAM16s" then return s16(raw) * 360 / 65536 end
    if enc == "BAM16u" then return raw * 360 / 65536 end
    if enc == "RATE16" then return s16(raw) / 1024 end
    if enc == "VEL16" then return s16(raw) / 128 end
    if enc == "BAM32s" then return s32(raw) * 360 / 4294967296 end
    if enc == "DIST32" then return s32(raw) / 8 end
    if enc == "SPEED16" then return raw / 1024 end
    return raw    -- TIME32 (ms), RAW16
end

local function hms(ms)
    local h = math.floor(ms / 3600000)
    local m = math.floor(ms / 60000) % 60
    local s = math.floor(ms / 1000) % 60
    return string.format("%02d:%02d:%02d.%03d", h, m, s, ms % 1000)
end

local function dir_name(d)
    return d == DIR_EC2INS and "EC->INS" or (d == DIR_INS2EC and "INS->EC" or "?->?")
end

local function other(d)
    return d == DIR_EC2INS and DIR_INS2EC or (d == DIR_INS2EC and DIR_EC2INS or 0)
end

-- the field word i (1-based) of a message of type t carries, and whether it is its last word
local function field_at(t, i)
    if i == 1 then return "header" end
    if i == 2 then return "test word 0xAAAA" end
    local n = type_words[t]
    if n ~= nil and i == n then return "test word 0x5555" end
    if t == 4 then return "test pattern" end
    for _, d in ipairs(msg_fields[t] or {}) do
        local nw = enc_words[d[4]] or 1
        if i >= d[3] and i < d[3] + nw then
            return d[2] .. (nw == 2 and (i == d[3] and " (msw)" or " (lsw)") or "")
        end
    end
    if n ~= nil and i > n then return "beyond the message" end
    return "?"
end

-- ---- the state of the first pass ----

local st = {}         -- per direction (the sender): the open transfer
local seq = {}        -- transfers numbered per sender
local info = {}       -- per packet number: what this packet was

local function reset()
    st = { [DIR_EC2INS] = nil, [DIR_INS2EC] = nil, [0] = nil }
    seq = { [DIR_EC2INS] = 0, [DIR_INS2EC] = 0, [0] = 0 }
    info = {}
end
reset()
function p.init() reset() end

local function validate(x)
    local w = x.words
    local n = #w
    if n == 0 then return "no words" end
    local t = math.floor(w[1] / 256)
    local ok_type
    if x.kind == "SOTM" then
        ok_type = (t == 4)
    elseif x.sender == DIR_EC2INS then
        ok_type = (t == 5) and (n < 3 or (w[3] % 65536) < 4)
    else
        ok_type = (t == 1 or t == 2 or t == 3)
    end
    if not ok_type then return "invalid message type" end
    local want = type_words[t]
    if want == nil or (w[1] % 256) ~= want or n ~= want then return "invalid number of words" end
    if w[2] ~= 0xAAAA or w[n] ~= 0x5555 then return "invalid test pattern" end
    if t == 4 then
        for i = 1, n do
            if w[i] ~= test_pattern[i] then return "invalid test pattern" end
        end
    end
    return nil
end

-- first pass: what the packet number num means, from the packet and the state
local function learn(num, t_s, d, is_ef, w)
    local r = { dir = d }
    if is_ef then
        local name = ef_names[w]
        r.ef = name
        if w == 0x0001 or w == 0x0002 then               -- SOM, SOTM
            local prev = st[d]
            if prev ~= nil and prev.state ~= "done" then
                r.note = string.format("abandons transfer %s#%d", dir_name(d), prev.n)
            end
            seq[d] = seq[d] + 1
            st[d] = { n = seq[d], kind = name, sender = d, t0 = t_s, f0 = num,
                      state = "wait_rtr", words = {} }
            r.xfer, r.step = st[d], name
        elseif w == 0x0003 then                            -- RTR answers the other's SOM/SOTM
            local x = st[other(d)]
            if x ~= nil and x.state == "wait_rtr" then
                x.state, x.t_rtr, x.f_rtr = "data", t_s, num
                r.xfer, r.step = x, "RTR"
                r.resp = (t_s - x.t0) * 1000
                r.resp_to = x.f0
            else
                r.unexpected = "RTR with no SOM/SOTM waiting"
            end
        elseif w == 0x0004 then                            -- EOM ends the sender's message
            local x = st[d]
            if x ~= nil and x.state == "data" then
                x.state, x.t_eom, x.f_eom = "wait_ack", t_s, num
                r.xfer, r.step = x, "EOM"
                r.msg = { words = x.words, kind = x.kind, err = validate(x) }
            else
                r.unexpected = "EOM with no transfer open"
            end
        elseif w == 0x0005 or w == 0x0006 then             -- ACK / NAK answer the other's
            local x = st[other(d)]
            if x ~= nil and (x.state == "wait_ack" or (w == 0x0006 and x.state == "wait_rtr")) then
                local since = x.state == "wait_ack" and x.t_eom or x.t0
                r.resp_to = x.state == "wait_ack" and x.f_eom or x.f0
                x.state = "done"
                x.result = name
                r.xfer, r.step, r.result = x, name, name
                if #x.words > 0 then
                    r.xmsg = type_tags[math.floor(x.words[1] / 256)] or "?"
                end
                r.resp = (t_s - since) * 1000
                r.total = (t_s - x.t0) * 1000
            else
                r.unexpected = name .. " with nothing awaiting it"
            end
        elseif w == 0x0101 or w == 0x0102 or w == 0x0104 then
            -- ATTN1 aborts what is open; ATTN2 (initialization) and ATTN4
            -- (disable) from the EC end everything as well
            for _, dd in ipairs({ DIR_EC2INS, DIR_INS2EC }) do
                local x = st[dd]
                if x ~= nil and x.state ~= "done" then
                    x.state, x.result = "done", name
                end
            end
            r.attn = name
        else
            r.unknown = true
        end
    else
        local x = st[d]
        if x ~= nil and (x.state == "data" or x.state == "wait_rtr") then
            if x.state == "wait_rtr" then
                r.unexpected = "data before RTR"
            end
            x.words[#x.words + 1] = w
            local i = #x.words
            r.xfer, r.index = x, i
            r.step = "data " .. i
            local t = math.floor(x.words[1] / 256)
            r.field = field_at(t, i)
            if i == 1 then
                r.field = string.format("header: %s, count %d", type_tags[t] or "type?", w % 256)
                if x.t_rtr ~= nil then
                    r.resp = (t_s - x.t_rtr) * 1000     -- RTR to the first word
                    r.resp_to = x.f_rtr
                end
            end
        else
            r.unexpected = "data word with no transfer open"
        end
    end
    if r.xfer ~= nil then
        r.n, r.sender = r.xfer.n, r.xfer.sender
        r.xfer = nil      -- keep what this packet needs, not the live state
    end
    return r
end

-- ---- the message tree ----

local function add_status(tree, v)
    for _, b in ipairs(status_bits) do
        if v % (b[1] * 2) >= b[1] then
            tree:add(string.format("bit: %s", b[2]))
        end
    end
    tree:add(f.status_sea, math.floor(v / 256) % 16)
end

local function add_message(tree, pinfo, m)
    local w = m.words
    local n = #w
    if n == 0 then
        tree:add_proto_expert_info(e_invalid, "EOM after no words")
        return
    end
    local ba = ByteArray.new()
    ba:set_size(2 * n)
    for i = 1, n do
        ba:set_index(2 * i - 2, math.floor(w[i] / 256))
        ba:set_index(2 * i - 1, w[i] % 256)
    end
    local tvb = ba:tvb("Message")
    local t = math.floor(w[1] / 256)
    local mt = tree:add(p, tvb(), string.format("Message: %s, %d words",
                                                type_tags[t] or string.format("type 0x%02X", t), n))
    mt:add(f.msg_type, tvb(0, 1), t)
    mt:add(f.msg_tag, tvb(0, 1), type_tags[t] or "?")
    mt:add(f.msg_count, tvb(1, 1), w[1] % 256)
    mt:add(f.msg_words, n)
    if n >= 2 then mt:add(f.test_first, tvb(2, 2), w[2]) end
    if n >= 3 then mt:add(f.test_last, tvb(2 * n - 2, 2), w[n]) end
    mt:add(f.msg_valid, m.err == nil)
    if m.err ~= nil then
        mt:add(f.msg_error, m.err)
        mt:add_proto_expert_info(e_invalid, m.err)
    end
    if t == 4 then
        local bad = 0
        for i = 1, n do
            if w[i] ~= test_pattern[i] then bad = bad + 1 end
        end
        bad = bad + math.abs(11 - n)
        mt:add(f.test_ok, bad == 0)
        mt:add(f.test_bad, bad)
        return
    end
    for _, d in ipairs(msg_fields[t] or {}) do
        local nw = enc_words[d[4]] or 1
        if d[3] + nw - 1 <= n then
            local raw = w[d[3]]
            if nw == 2 then raw = raw * 65536 + w[d[3] + 1] end
            local v = decode(d[4], raw)
            local range = tvb(2 * (d[3] - 1), 2 * nw)
            local item
            if d[4] == "TIME32" then
                item = mt:add(f[d[1]], range, v)
                item:append_text(string.format(" = %s (TIME32)", hms(v)))
            elseif d[4] == "RAW16" then
                item = mt:add(f[d[1]], range, v)
                item:append_text(" (RAW16)")
                if d[2] == "STATUS" then
                    add_status(item, v)
                elseif d[1] == "sel.data_id" then
                    item:add(f.sel_att, v % 2 == 1)
                    item:add(f.sel_nav, math.floor(v / 2) % 2 == 1)
                end
            else
                item = mt:add(f[d[1]], range, v)
                item:append_text(string.format(" (%s 0x%0" .. (4 * nw) .. "X)", d[4], raw))
            end
        end
    end
end

-- ---- the dissector ----

function p.dissector(tvb, pinfo, tree)
    pinfo.cols.protocol = "INSLINK"
    local len = tvb:len()
    local d = 0
    local fd = f_pkt_dir()
    if fd ~= nil then d = fd.value end
    local root = tree:add(p, tvb(), "INS-EC word link")
    root:add(f.dir, d):set_generated()

    local b0 = len >= 1 and tvb(0, 1):uint() or -1
    local good = len == 4 and (b0 == LINE_DATA or b0 == LINE_EF) and
                 check_of(tvb(0, 1):uint(), tvb(1, 1):uint(), tvb(2, 1):uint()) == tvb(3, 1):uint()
    if not good then
        -- discarded bytes: a bad line code or check; the receiver slid past them
        root:add(f.discarded, tvb())
        if len == 4 and (b0 == LINE_DATA or b0 == LINE_EF) then
            local want = check_of(tvb(0, 1):uint(), tvb(1, 1):uint(), tvb(2, 1):uint())
            root:add(f.line, tvb(0, 1))
            root:add(f.word, tvb(1, 2))
            local ci = root:add(f.check, tvb(3, 1))
            root:add(f.check_ok, false):set_generated()
            ci:add_proto_expert_info(e_bad_check, string.format("Bad check 0x%02X, want 0x%02X",
                                                                tvb(3, 1):uint(), want))
        end
        root:add_proto_expert_info(e_discarded, string.format("%d byte(s) discarded", len))
        pinfo.cols.info = string.format("%s %d byte(s) discarded (link error)", dir_name(d), len)
        return len
    end
    local is_ef = b0 == LINE_EF
    local w = tvb(1, 2):uint()
    root:add(f.line, tvb(0, 1))
    root:add(f.word, tvb(1, 2))
    root:add(f.check, tvb(3, 1))
    root:add(f.check_ok, true):set_generated()

    local r = info[pinfo.number]
    if r == nil then
        r = learn(pinfo.number, pinfo.abs_ts, d, is_ef, w)
        info[pinfo.number] = r
    end

    local text
    if is_ef then
        local name = ef_names[w]
        root:add(f.ef, tvb(1, 2))
        root:add(f.ef_name, tvb(1, 2), name or "unknown")
        text = string.format("%s EF %s", dir_name(d), name or string.format("0x%04X", w))
        if r.unknown then
            root:add_proto_expert_info(e_unknown_ef)
        end
        if r.attn ~= nil then
            root:add_proto_expert_info(e_attn, r.attn)
        end
    else
        root:add(f.data, tvb(1, 2))
        text = string.format("%s D 0x%04X", dir_name(d), w)
    end
    if r.n ~= nil then
        local xt = root:add(f.transfer, r.n):set_generated()
        xt:append_text(string.format(" (%s, started by %s)", r.sender == d and "this side" or "the other side",
                                     dir_name(r.sender)))
        root:add(f.sender, dir_name(r.sender)):set_generated()
        root:add(f.step, r.step):set_generated()
        text = text .. string.format(" #%d", r.n)
    end
    if r.index ~= nil then
        root:add(f.word_index, r.index):set_generated()
        root:add(f.word_field, r.field):set_generated()
        text = text .. string.format(" w%d %s", r.index, r.field)
    end
    if r.resp ~= nil then
        root:add(f.resp_time, r.resp):set_generated()
        if r.resp_to ~= nil then
            root:add(f.resp_to, r.resp_to):set_generated()
        end
        text = text .. string.format(" (%.3f ms)", r.resp)
    end
    if r.result ~= nil then
        root:add(f.result, r.result):set_generated()
        if r.xmsg ~= nil then
            root:add(f.xmsg, r.xmsg):set_generated()
            text = text .. " " .. r.xmsg
        end
        if r.total ~= nil then
            root:add(f.xfer_time, r.total):set_generated()
        end
        if r.result == "NAK" then
            root:add_proto_expert_info(e_nak)
        end
    end
    if r.note ~= nil then
        root:add_proto_expert_info(e_unexpected, r.note)
        text = text .. " (" .. r.note .. ")"
    end
    if r.unexpected ~= nil then
        root:add_proto_expert_info(e_unexpected, r.unexpected)
        text = text .. " (" .. r.unexpected .. ")"
    end
    if r.msg ~= nil then
        add_message(root, pinfo, r.msg)
        local t = #r.msg.words > 0 and math.floor(r.msg.words[1] / 256) or 0
        text = text .. string.format(": %s, %d words%s", type_tags[t] or "?", #r.msg.words,
                                     r.msg.err ~= nil and (" - " .. r.msg.err) or "")
    end
    pinfo.cols.info = text
    return len
end

DissectorTable.get("wtap_encap"):add(wtap_encaps.USER0, p)
