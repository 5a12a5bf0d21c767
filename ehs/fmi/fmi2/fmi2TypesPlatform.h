/* FMI 2.0 platform types, written from the FMI 2.0.x specification (section 2.1.2). */
#ifndef fmi2TypesPlatform_h
#define fmi2TypesPlatform_h

#define fmi2TypesPlatform "default"

typedef void* fmi2Component;            /* an instance of an FMU */
typedef void* fmi2ComponentEnvironment; /* the importer's pointer, passed back to the callbacks */
typedef void* fmi2FMUstate;             /* a copy of an instance's internal state */
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0

#endif
