/* json.h: the little JSON writing the tools' --json reports need. */
#ifndef EAW_JSON_H
#define EAW_JSON_H

#include <stdio.h>

/* Writes s as a JSON string literal (quoted, escaped); NULL writes null. Bytes that are not
 * well-formed UTF-8 are written as the escapes of U+DC80..U+DCFF (json.c says why). */
void eaw_json_str(FILE *out, const char *s);
/* Writes a number; non-finite values become null (JSON has no NaN). */
void eaw_json_num(FILE *out, double v);

#endif
