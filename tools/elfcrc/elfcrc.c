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
#include "elfcrc.h"

#define RECORD_SYMBOL "bit_crc_record"
#define BASE_SYMBOL "__executable_start"

typedef struct {
    uint64_t vaddr, offset, size;
} range_t;

/* The checksummed ranges: every non-writable PT_LOAD with bytes. */
static int covered(const elfcrc_elf_t *e, range_t *r, unsigned *n)
{
    *n = 0;
    for (unsigned i = 0; i < elfcrc_phnum(e); i++) {
        elfcrc_phdr_t p;
        if (elfcrc_phdr(e, i, &p) != 0) {
            return -1;
        }
        if (p.type != PT_LOAD || (p.flags & PF_W) != 0 || p.filesz == 0) {
            continue;
        }
        if (p.filesz != p.memsz) {
            return elfcrc_fail(e, "a read-only segment has bytes not in the file");
        }
        if (!elfcrc_in_file(e, p.offset, p.filesz)) {
            return elfcrc_fail(e, "segment outside the file");
        }
        if (*n == BIT_CRC_MAX_RANGES) {
            return elfcrc_fail(e, "more read-only segments than the record holds");
        }
        r[*n].vaddr = p.vaddr;
        r[*n].offset = p.offset;
        r[*n].size = p.filesz;
        (*n)++;
    }
    if (*n == 0) {
        return elfcrc_fail(e, "no read-only loadable segment");
    }
    return 0;
}

/* Build the record the image should hold; *rec_off = its file offset. */
static int make_record(const elfcrc_elf_t *e, bit_crc_record_t *rec, uint64_t *rec_off)
{
    uint64_t base, bsz, rv, rsz;
    unsigned bndx, rndx;
    if (elfcrc_find_symbol(e, BASE_SYMBOL, &base, &bsz, &bndx) != 0 ||
        elfcrc_find_symbol(e, RECORD_SYMBOL, &rv, &rsz, &rndx) != 0) {
        return -1;
    }
    if (rsz != sizeof(bit_crc_record_t)) {
        return elfcrc_fail(e, RECORD_SYMBOL " has the wrong size");
    }
    if (elfcrc_symbol_offset(e, rv, rsz, rndx, rec_off) != 0) {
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
            return elfcrc_fail(e, "segment not addressable from " BASE_SYMBOL);
        }
        if (rv + rsz > r[i].vaddr && rv < r[i].vaddr + r[i].size) {
            return elfcrc_fail(e, RECORD_SYMBOL " lies in a checksummed segment");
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
        elfcrc_wr32(out + 4 * i, w[i]);
    }
}

static int write_at(const elfcrc_elf_t *e, uint64_t off, const uint8_t *bytes, size_t n)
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
    return ok ? 0 : elfcrc_fail(e, "write error");
}

/* Tests only: invert the middle byte of a symbol in the checksummed part. */
static int flip_symbol(const elfcrc_elf_t *e, const char *name)
{
    uint64_t v, sz, off;
    unsigned ndx, n;
    range_t r[BIT_CRC_MAX_RANGES];
    if (elfcrc_find_symbol(e, name, &v, &sz, &ndx) != 0) {
        return -1;
    }
    if (sz == 0) {
        return elfcrc_fail(e, "that symbol has no size");
    }
    if (elfcrc_symbol_offset(e, v, sz, ndx, &off) != 0 || covered(e, r, &n) != 0) {
        return -1;
    }
    off += sz / 2;
    int inside = 0;
    for (unsigned i = 0; i < n; i++) {
        inside |= off >= r[i].offset && off < r[i].offset + r[i].size;
    }
    if (!inside) {
        return elfcrc_fail(e, "that symbol is not in the checksummed segments");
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
    elfcrc_elf_t e;
    if (elfcrc_load(&e, path) != 0) {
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
