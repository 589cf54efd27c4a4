/* elfcrc.h - what elfcrc.c (the record, the stamp) takes from elfcrc_elf.c
 * (the ELF image read and its headers, field by field). */
#ifndef ELFCRC_H
#define ELFCRC_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    const char *path;
    uint8_t *buf;
    size_t len;
    int is64;
} elfcrc_elf_t;

/* the headers, read field by field (no alignment assumptions) */
typedef struct {
    uint32_t type, flags;
    uint64_t offset, vaddr, filesz, memsz;
} elfcrc_phdr_t;

typedef struct {
    uint32_t name, type;
    uint64_t addr, offset, size, link, entsize;
} elfcrc_shdr_t;

/* "elfcrc: PATH: what" on stderr. Returns -1. */
int elfcrc_fail(const elfcrc_elf_t *e, const char *what);
/* n (1..8) little-endian bytes at p, and a 32-bit one written */
uint64_t elfcrc_rd(const uint8_t *p, unsigned n);
void elfcrc_wr32(uint8_t *p, uint32_t v);
/* True if [off, off + size) lies within the file. */
int elfcrc_in_file(const elfcrc_elf_t *e, uint64_t off, uint64_t size);
/* The whole file read and its ELF header checked: 0, or -1 (said). */
int elfcrc_load(elfcrc_elf_t *e, const char *path);
/* Program header i, section header i, and how many there are: 0 or -1. */
int elfcrc_phdr(const elfcrc_elf_t *e, unsigned i, elfcrc_phdr_t *p);
unsigned elfcrc_phnum(const elfcrc_elf_t *e);
unsigned elfcrc_shnum(const elfcrc_elf_t *e);
int elfcrc_shdr(const elfcrc_elf_t *e, unsigned i, elfcrc_shdr_t *s);
/* Find a symbol in .symtab: its value, size and section index. */
int elfcrc_find_symbol(const elfcrc_elf_t *e, const char *name, uint64_t *value, uint64_t *size,
                       unsigned *shndx);
/* File offset of the bytes of [value, value + size) of a symbol. */
int elfcrc_symbol_offset(const elfcrc_elf_t *e, uint64_t value, uint64_t size, unsigned shndx,
                         uint64_t *off);

#endif
