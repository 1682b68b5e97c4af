/* Shared by the C test programs: the whole of a text file, NUL-terminated (NULL when it
 * cannot be read); the caller frees it. */
#ifndef HOULE_TESTS_READ_FILE_H
#define HOULE_TESTS_READ_FILE_H

#include <stdio.h>
#include <stdlib.h>

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *text;
    long len;
    if (f == NULL) {
        return NULL;
    }
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fseek(f, 0, SEEK_SET);
    text = (char *)malloc((size_t)len + 1);
    if (text != NULL && fread(text, 1, (size_t)len, f) != (size_t)len) {
        free(text);
        text = NULL;
    }
    if (text != NULL) {
        text[len] = '\0';
    }
    fclose(f);
    return text;
}

#endif
