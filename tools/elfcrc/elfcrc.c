/* elfcrc - the post-link step of initial BIT's memory checksum (bit.h).
 *
 * Reads an ELF image (32- or 64-bit, little-endian: the host's PIE and the
 * board's image), computes the CRC-32 of its code and read-only data - the
 * bytes of every loadable segment that is not writable, as they are in the
 * file and therefore in memory once loaded (a PIE's text is position
 * independent, so nothing relocates it) - and writes the reference record
 * into the image's bit_crc_record object (a writable .data object, so not
 * itself covered). The ranges are recorded as offsets from
 * __executable_start, which the BIT adds to the running image's own
 * __executable_start. The CRC is bit_crc32() of bit/bit_crc.c, the code the
 * BIT runs.
 *
 *   elfcrc [-q] FILE             stamp FILE
 *   elfcrc --check [-q] FILE     verify the stamp (exit 1 if wrong or absent)
 *   elfcrc --flip SYMBOL FILE    tests only: invert the middle byte of
 *                                SYMBOL's contents in FILE, which must lie
 *                                in the checksummed segments
 * Exit status: 0 ok, 1 failure, 2 usage. */
#include <elf.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bit.h"

#define RECORD_SYMBOL "bit_crc_record"
#define BASE_SYMBOL "__executable_start"

typedef struct {
    const char *path;
    uint8_t *buf;
    size_t len;
    int is64;
} elf_t;

typedef struct {
    uint64_t vaddr, offset, size;
} range_t;

static int fail(const elf_t *e, const char *what)
{
    fprintf(stderr, "elfcrc: %s: %s\n", e->path, what);
    return -1;
}

static uint64_t rd(const uint8_t *p, unsigned n)
{
    uint64_t v = 0;
    for (unsigned i = n; i-- > 0;) {
        v = (v << 8) | p[i];
    }
    return v;
}

static void wr32(uint8_t *p, uint32_t v)
{
    for (unsigned i = 0; i < 4; i++) {
        p[i] = (uint8_t)(v >> (8 * i));
    }
}

static int in_file(const elf_t *e, uint64_t off, uint64_t size)
{
    return off <= e->len && size <= e->len - off;
}

static int load(elf_t *e, const char *path)
{
    memset(e, 0, sizeof *e);
    e->path = path;
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "elfcrc: %s: %s\n", path, strerror(errno));
        return -1;
    }
    size_t cap = 1u << 20;
    e->buf = malloc(cap);
    while (e->buf != NULL) {
        e->len += fread(e->buf + e->len, 1, cap - e->len, f);
        if (e->len < cap) {
            break;
        }
        cap *= 2;
        uint8_t *nb = realloc(e->buf, cap);
        if (nb == NULL) {
            free(e->buf);
        }
        e->buf = nb;
    }
    int err = ferror(f);
    fclose(f);
    if (e->buf == NULL || err) {
        return fail(e, "read error or out of memory");
    }
    const uint8_t *h = e->buf;
    if (e->len < EI_NIDENT || memcmp(h, ELFMAG, SELFMAG) != 0) {
        return fail(e, "not an ELF file");
    }
    if (h[EI_DATA] != ELFDATA2LSB) {
        return fail(e, "not little-endian");
    }
    if (h[EI_CLASS] != ELFCLASS32 && h[EI_CLASS] != ELFCLASS64) {
        return fail(e, "unknown ELF class");
    }
    e->is64 = h[EI_CLASS] == ELFCLASS64;
    if (e->len < (e->is64 ? sizeof(Elf64_Ehdr) : sizeof(Elf32_Ehdr))) {
        return fail(e, "truncated ELF header");
    }
    return 0;
}

/* ---- headers, read field by field (no alignment assumptions) ---- */

typedef struct {
    uint32_t type, flags;
    uint64_t offset, vaddr, filesz, memsz;
} phdr_t;

typedef struct {
    uint32_t name, type;
    uint64_t addr, offset, size, link, entsize;
} shdr_t;

static int get_phdr(const elf_t *e, unsigned i, phdr_t *p)
{
    const uint8_t *h = e->buf;
    uint64_t phoff = e->is64 ? rd(h + 32, 8) : rd(h + 28, 4);
    unsigned phentsize = (unsigned)rd(h + (e->is64 ? 54 : 42), 2);
    uint64_t off = phoff + (uint64_t)i * phentsize;
    if (!in_file(e, off, e->is64 ? sizeof(Elf64_Phdr) : sizeof(Elf32_Phdr))) {
        return fail(e, "program header outside the file");
    }
    const uint8_t *q = e->buf + off;
    if (e->is64) {
        p->type = (uint32_t)rd(q, 4);
        p->flags = (uint32_t)rd(q + 4, 4);
        p->offset = rd(q + 8, 8);
        p->vaddr = rd(q + 16, 8);
        p->filesz = rd(q + 32, 8);
        p->memsz = rd(q + 40, 8);
    } else {
        p->type = (uint32_t)rd(q, 4);
        p->offset = rd(q + 4, 4);
        p->vaddr = rd(q + 8, 4);
        p->filesz = rd(q + 16, 4);
        p->memsz = rd(q + 20, 4);
        p->flags = (uint32_t)rd(q + 24, 4);
    }
    return 0;
}

static unsigned phnum(const elf_t *e)
{
    return (unsigned)rd(e->buf + (e->is64 ? 56 : 44), 2);
}

static unsigned shnum(const elf_t *e)
{
    return (unsigned)rd(e->buf + (e->is64 ? 60 : 48), 2);
}

static int get_shdr(const elf_t *e, unsigned i, shdr_t *s)
{
    const uint8_t *h = e->buf;
    uint64_t shoff = e->is64 ? rd(h + 40, 8) : rd(h + 32, 4);
    unsigned shentsize = (unsigned)rd(h + (e->is64 ? 58 : 46), 2);
    uint64_t off = shoff + (uint64_t)i * shentsize;
    if (!in_file(e, off, e->is64 ? sizeof(Elf64_Shdr) : sizeof(Elf32_Shdr))) {
        return fail(e, "section header outside the file");
    }
    const uint8_t *q = e->buf + off;
    s->name = (uint32_t)rd(q, 4);
    s->type = (uint32_t)rd(q + 4, 4);
    if (e->is64) {
        s->addr = rd(q + 16, 8);
        s->offset = rd(q + 24, 8);
        s->size = rd(q + 32, 8);
        s->link = rd(q + 40, 4);
        s->entsize = rd(q + 56, 8);
    } else {
        s->addr = rd(q + 12, 4);
        s->offset = rd(q + 16, 4);
        s->size = rd(q + 20, 4);
        s->link = rd(q + 24, 4);
        s->entsize = rd(q + 36, 4);
    }
    return 0;
}

/* Find a symbol in .symtab: its value, size and section index. */
static int find_symbol(const elf_t *e, const char *name, uint64_t *value, uint64_t *size,
                       unsigned *shndx)
{
    unsigned n = shnum(e);
    for (unsigned i = 0; i < n; i++) {
        shdr_t s, str;
        if (get_shdr(e, i, &s) != 0) {
            return -1;
        }
        if (s.type != SHT_SYMTAB) {
            continue;
        }
        if (get_shdr(e, (unsigned)s.link, &str) != 0 || !in_file(e, s.offset, s.size) ||
            !in_file(e, str.offset, str.size) || s.entsize == 0) {
            return fail(e, "bad symbol table");
        }
        for (uint64_t k = 0; k < s.size / s.entsize; k++) {
            const uint8_t *q = e->buf + s.offset + k * s.entsize;
            uint32_t nm = (uint32_t)rd(q, 4);
            uint64_t v, sz;
            unsigned ndx;
            if (e->is64) {
                ndx = (unsigned)rd(q + 6, 2);
                v = rd(q + 8, 8);
                sz = rd(q + 16, 8);
            } else {
                v = rd(q + 4, 4);
                sz = rd(q + 8, 4);
                ndx = (unsigned)rd(q + 14, 2);
            }
            if (nm >= str.size) {
                continue;
            }
            const char *sn = (const char *)e->buf + str.offset + nm;
            size_t maxlen = (size_t)(str.size - nm);
            if (strnlen(sn, maxlen) < maxlen && strcmp(sn, name) == 0 && ndx != SHN_UNDEF) {
                *value = v;
                *size = sz;
                *shndx = ndx;
                return 0;
            }
        }
    }
    fprintf(stderr, "elfcrc: %s: no symbol %s\n", e->path, name);
    return -1;
}

/* File offset of the bytes of [value, value + size) of a symbol. */
static int symbol_offset(const elf_t *e, uint64_t value, uint64_t size, unsigned shndx,
                         uint64_t *off)
{
    shdr_t s;
    if (shndx == SHN_ABS || shndx >= shnum(e) || get_shdr(e, shndx, &s) != 0) {
        return fail(e, "symbol not in a section");
    }
    if (s.type == SHT_NOBITS || value < s.addr || value - s.addr > s.size ||
        size > s.size - (value - s.addr) || !in_file(e, s.offset + (value - s.addr), size)) {
        return fail(e, "symbol has no bytes in the file");
    }
    *off = s.offset + (value - s.addr);
    return 0;
}

/* The checksummed ranges: every non-writable PT_LOAD with bytes. */
static int covered(const elf_t *e, range_t *r, unsigned *n)
{
    *n = 0;
    for (unsigned i = 0; i < phnum(e); i++) {
        phdr_t p;
        if (get_phdr(e, i, &p) != 0) {
            return -1;
        }
        if (p.type != PT_LOAD || (p.flags & PF_W) != 0 || p.filesz == 0) {
            continue;
        }
        if (p.filesz != p.memsz) {
            return fail(e, "a read-only segment has bytes not in the file");
        }
        if (!in_file(e, p.offset, p.filesz)) {
            return fail(e, "segment outside the file");
        }
        if (*n == BIT_CRC_MAX_RANGES) {
            return fail(e, "more read-only segments than the record holds");
        }
        r[*n].vaddr = p.vaddr;
        r[*n].offset = p.offset;
        r[*n].size = p.filesz;
        (*n)++;
    }
    if (*n == 0) {
        return fail(e, "no read-only loadable segment");
    }
    return 0;
}

/* Build the record the image should hold; *rec_off = its file offset. */
static int make_record(const elf_t *e, bit_crc_record_t *rec, uint64_t *rec_off)
{
    uint64_t base, bsz, rv, rsz;
    unsigned bndx, rndx;
    if (find_symbol(e, BASE_SYMBOL, &base, &bsz, &bndx) != 0 ||
        find_symbol(e, RECORD_SYMBOL, &rv, &rsz, &rndx) != 0) {
        return -1;
    }
    if (rsz != sizeof(bit_crc_record_t)) {
        return fail(e, RECORD_SYMBOL " has the wrong size");
    }
    if (symbol_offset(e, rv, rsz, rndx, rec_off) != 0) {
        return -1;
    }
    range_t r[BIT_CRC_MAX_RANGES];
    unsigned n;
    if (covered(e, r, &n) != 0) {
        return -1;
    }
    memset(rec, 0, sizeof *rec);
    rec->magic = BIT_CRC_MAGIC_STAMPED;
    rec->nranges = n;
    uint32_t crc = 0;
    for (unsigned i = 0; i < n; i++) {
        if (r[i].vaddr < base || r[i].vaddr - base > 0xffffffffu || r[i].size > 0xffffffffu) {
            return fail(e, "segment not addressable from " BASE_SYMBOL);
        }
        if (rv + rsz > r[i].vaddr && rv < r[i].vaddr + r[i].size) {
            return fail(e, RECORD_SYMBOL " lies in a checksummed segment");
        }
        rec->range[i].off = (uint32_t)(r[i].vaddr - base);
        rec->range[i].len = (uint32_t)r[i].size;
        crc = bit_crc32(crc, e->buf + r[i].offset, (size_t)r[i].size);
    }
    rec->crc = crc;
    rec->check = bit_crc_record_check(rec);
    return 0;
}

static void record_bytes(const bit_crc_record_t *rec, uint8_t out[sizeof(bit_crc_record_t)])
{
    const uint32_t *w = (const uint32_t *)rec;
    for (size_t i = 0; i < sizeof *rec / 4; i++) {
        wr32(out + 4 * i, w[i]);
    }
}

static int write_at(const elf_t *e, uint64_t off, const uint8_t *bytes, size_t n)
{
    FILE *f = fopen(e->path, "r+b");
    if (f == NULL) {
        fprintf(stderr, "elfcrc: %s: %s\n", e->path, strerror(errno));
        return -1;
    }
    int ok = fseek(f, (long)off, SEEK_SET) == 0 && fwrite(bytes, 1, n, f) == n;
    if (fclose(f) != 0) {
        ok = 0;
    }
    return ok ? 0 : fail(e, "write error");
}

/* Tests only: invert the middle byte of a symbol in the checksummed part. */
static int flip_symbol(const elf_t *e, const char *name)
{
    uint64_t v, sz, off;
    unsigned ndx, n;
    range_t r[BIT_CRC_MAX_RANGES];
    if (find_symbol(e, name, &v, &sz, &ndx) != 0) {
        return -1;
    }
    if (sz == 0) {
        return fail(e, "that symbol has no size");
    }
    if (symbol_offset(e, v, sz, ndx, &off) != 0 || covered(e, r, &n) != 0) {
        return -1;
    }
    off += sz / 2;
    int inside = 0;
    for (unsigned i = 0; i < n; i++) {
        inside |= off >= r[i].offset && off < r[i].offset + r[i].size;
    }
    if (!inside) {
        return fail(e, "that symbol is not in the checksummed segments");
    }
    uint8_t b = (uint8_t)~e->buf[off];
    if (write_at(e, off, &b, 1) != 0) {
        return -1;
    }
    printf("elfcrc: %s: byte at file offset 0x%llx (%s+%llu) 0x%02x -> 0x%02x\n", e->path,
           (unsigned long long)off, name, (unsigned long long)(sz / 2), e->buf[off], b);
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: elfcrc [-q] FILE | elfcrc --check [-q] FILE | "
               "elfcrc --flip SYMBOL FILE\n");
}

int main(int argc, char **argv)
{
    int check = 0, quiet = 0;
    const char *flip = NULL, *path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--check") == 0) {
            check = 1;
        } else if (strcmp(argv[i], "-q") == 0 || strcmp(argv[i], "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(argv[i], "--flip") == 0 && i + 1 < argc) {
            flip = argv[++i];
        } else if (strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] != '-' && path == NULL) {
            path = argv[i];
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (path == NULL || (check && flip != NULL)) {
        usage(stderr);
        return 2;
    }
    elf_t e;
    if (load(&e, path) != 0) {
        free(e.buf);
        return 1;
    }
    int rc = 1;
    bit_crc_record_t rec;
    uint64_t rec_off;
    if (flip != NULL) {
        rc = flip_symbol(&e, flip) == 0 ? 0 : 1;
    } else if (make_record(&e, &rec, &rec_off) == 0) {
        uint8_t bytes[sizeof rec];
        record_bytes(&rec, bytes);
        if (check) {
            rc = memcmp(e.buf + rec_off, bytes, sizeof bytes) == 0 ? 0 : 1;
            if (!quiet || rc != 0) {
                printf("elfcrc: %s: %s (CRC-32 0x%08x over %u range(s))\n", path,
                       rc == 0 ? "stamp matches" : "stamp missing or wrong", rec.crc,
                       rec.nranges);
            }
        } else {
            rc = write_at(&e, rec_off, bytes, sizeof bytes) == 0 ? 0 : 1;
            if (rc == 0 && !quiet) {
                uint32_t total = 0;
                for (unsigned i = 0; i < rec.nranges; i++) {
                    total += rec.range[i].len;
                }
                printf("elfcrc: %s: CRC-32 0x%08x over %u bytes in %u segment(s), stamped\n",
                       path, rec.crc, total, rec.nranges);
            }
        }
    }
    free(e.buf);
    return rc;
}
