password: hunter2
api_key: 0123456789abcdef
