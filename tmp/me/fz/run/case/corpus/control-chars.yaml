name: "tab\there"
