/* elfcrc_elf.c - the ELF image of elfcrc (elfcrc.h): loaded whole, its
 * program and section headers and its symbols read field by field. */
#include <elf.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "elfcrc.h"


int elfcrc_fail(const elfcrc_elf_t *e, const char *what)
{
    fprintf(stderr, "elfcrc: %s: %s\n", e->path, what);
    return -1;
}

uint64_t elfcrc_rd(const uint8_t *p, unsigned n)
{
    uint64_t v = 0;
    for (unsigned i = n; i-- > 0;) {
        v = (v << 8) | p[i];
    }
    return v;
}

void elfcrc_wr32(uint8_t *p, uint32_t v)
{
    for (unsigned i = 0; i < 4; i++) {
        p[i] = (uint8_t)(v >> (8 * i));
    }
}

int elfcrc_in_file(const elfcrc_elf_t *e, uint64_t off, uint64_t size)
{
    return off <= e->len && size <= e->len - off;
}

int elfcrc_load(elfcrc_elf_t *e, const char *path)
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
        return elfcrc_fail(e, "read error or out of memory");
    }
    const uint8_t *h = e->buf;
    if (e->len < EI_NIDENT || memcmp(h, ELFMAG, SELFMAG) != 0) {
        return elfcrc_fail(e, "not an ELF file");
    }
    if (h[EI_DATA] != ELFDATA2LSB) {
        return elfcrc_fail(e, "not little-endian");
    }
    if (h[EI_CLASS] != ELFCLASS32 && h[EI_CLASS] != ELFCLASS64) {
        return elfcrc_fail(e, "unknown ELF class");
    }
    e->is64 = h[EI_CLASS] == ELFCLASS64;
    if (e->len < (e->is64 ? sizeof(Elf64_Ehdr) : sizeof(Elf32_Ehdr))) {
        return elfcrc_fail(e, "truncated ELF header");
    }
    return 0;
}

/* ---- headers, read field by field (no alignment assumptions) ---- */


int elfcrc_phdr(const elfcrc_elf_t *e, unsigned i, elfcrc_phdr_t *p)
{
    const uint8_t *h = e->buf;
    uint64_t phoff = e->is64 ? elfcrc_rd(h + 32, 8) : elfcrc_rd(h + 28, 4);
    unsigned phentsize = (unsigned)elfcrc_rd(h + (e->is64 ? 54 : 42), 2);
    uint64_t off = phoff + (uint64_t)i * phentsize;
    if (!elfcrc_in_file(e, off, e->is64 ? sizeof(Elf64_Phdr) : sizeof(Elf32_Phdr))) {
        return elfcrc_fail(e, "program header outside the file");
    }
    const uint8_t *q = e->buf + off;
    if (e->is64) {
        p->type = (uint32_t)elfcrc_rd(q, 4);
        p->flags = (uint32_t)elfcrc_rd(q + 4, 4);
        p->offset = elfcrc_rd(q + 8, 8);
        p->vaddr = elfcrc_rd(q + 16, 8);
        p->filesz = elfcrc_rd(q + 32, 8);
        p->memsz = elfcrc_rd(q + 40, 8);
    } else {
        p->type = (uint32_t)elfcrc_rd(q, 4);
        p->offset = elfcrc_rd(q + 4, 4);
        p->vaddr = elfcrc_rd(q + 8, 4);
        p->filesz = elfcrc_rd(q + 16, 4);
        p->memsz = elfcrc_rd(q + 20, 4);
        p->flags = (uint32_t)elfcrc_rd(q + 24, 4);
    }
    return 0;
}

unsigned elfcrc_phnum(const elfcrc_elf_t *e)
{
    return (unsigned)elfcrc_rd(e->buf + (e->is64 ? 56 : 44), 2);
}

unsigned elfcrc_shnum(const elfcrc_elf_t *e)
{
    return (unsigned)elfcrc_rd(e->buf + (e->is64 ? 60 : 48), 2);
}

int elfcrc_shdr(const elfcrc_elf_t *e, unsigned i, elfcrc_shdr_t *s)
{
    const uint8_t *h = e->buf;
    uint64_t shoff = e->is64 ? elfcrc_rd(h + 40, 8) : elfcrc_rd(h + 32, 4);
    unsigned shentsize = (unsigned)elfcrc_rd(h + (e->is64 ? 58 : 46), 2);
    uint64_t off = shoff + (uint64_t)i * shentsize;
    if (!elfcrc_in_file(e, off, e->is64 ? sizeof(Elf64_Shdr) : sizeof(Elf32_Shdr))) {
        return elfcrc_fail(e, "section header outside the file");
    }
    const uint8_t *q = e->buf + off;
    s->name = (uint32_t)elfcrc_rd(q, 4);
    s->type = (uint32_t)elfcrc_rd(q + 4, 4);
    if (e->is64) {
        s->addr = elfcrc_rd(q + 16, 8);
        s->offset = elfcrc_rd(q + 24, 8);
        s->size = elfcrc_rd(q + 32, 8);
        s->link = elfcrc_rd(q + 40, 4);
        s->entsize = elfcrc_rd(q + 56, 8);
    } else {
        s->addr = elfcrc_rd(q + 12, 4);
        s->offset = elfcrc_rd(q + 16, 4);
        s->size = elfcrc_rd(q + 20, 4);
        s->link = elfcrc_rd(q + 24, 4);
        s->entsize = elfcrc_rd(q + 36, 4);
    }
    return 0;
}

/* Find a symbol in .symtab: its value, size and section index. */
int elfcrc_find_symbol(const elfcrc_elf_t *e, const char *name, uint64_t *value, uint64_t *size,
                       unsigned *shndx)
{
    unsigned n = elfcrc_shnum(e);
    for (unsigned i = 0; i < n; i++) {
        elfcrc_shdr_t s, str;
        if (elfcrc_shdr(e, i, &s) != 0) {
            return -1;
        }
        if (s.type != SHT_SYMTAB) {
            continue;
        }
        if (elfcrc_shdr(e, (unsigned)s.link, &str) != 0 || !elfcrc_in_file(e, s.offset, s.size) ||
            !elfcrc_in_file(e, str.offset, str.size) || s.entsize == 0) {
            return elfcrc_fail(e, "bad symbol table");
        }
        for (uint64_t k = 0; k < s.size / s.entsize; k++) {
            const uint8_t *q = e->buf + s.offset + k * s.entsize;
            uint32_t nm = (uint32_t)elfcrc_rd(q, 4);
            uint64_t v, sz;
            unsigned ndx;
            if (e->is64) {
                ndx = (unsigned)elfcrc_rd(q + 6, 2);
                v = elfcrc_rd(q + 8, 8);
                sz = elfcrc_rd(q + 16, 8);
            } else {
                v = elfcrc_rd(q + 4, 4);
                sz = elfcrc_rd(q + 8, 4);
                ndx = (unsigned)elfcrc_rd(q + 14, 2);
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
int elfcrc_symbol_offset(const elfcrc_elf_t *e, uint64_t value, uint64_t size, unsigned shndx,
                         uint64_t *off)
{
    elfcrc_shdr_t s;
    if (shndx == SHN_ABS || shndx >= elfcrc_shnum(e) || elfcrc_shdr(e, shndx, &s) != 0) {
        return elfcrc_fail(e, "symbol not in a section");
    }
    if (s.type == SHT_NOBITS || value < s.addr || value - s.addr > s.size ||
        size > s.size - (value - s.addr) || !elfcrc_in_file(e, s.offset + (value - s.addr), size)) {
        return elfcrc_fail(e, "symbol has no bytes in the file");
    }
    *off = s.offset + (value - s.addr);
    return 0;
}
